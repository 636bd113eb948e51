// The FollowScript action (follow_script_server.h).
#include "follow_script_server.h"

#include "ros_adapters.h"

#include <algorithm>

namespace skater_driver
{
FollowScriptServer::FollowScriptServer(ros::NodeHandle& pnh, const std::string& name, Load load, Run run,
                                       ProgressTracker& progress, LoopClient& client, double feedback_rate,
                                       const std::atomic<bool>& running)
  : load_(std::move(load))
  , run_(std::move(run))
  , progress_(progress)
  , client_(client)
  , feedback_rate_(std::max(1.0, feedback_rate))
  , running_(running)
{
  server_.reset(new Server(
      pnh, name, [this](const skater_msgs::FollowScriptGoalConstPtr& goal) { execute(goal); }, false));
}

void FollowScriptServer::start()
{
  server_->start();
}

void FollowScriptServer::shutdown()
{
  server_->shutdown();
}

void FollowScriptServer::execute(const skater_msgs::FollowScriptGoalConstPtr& goal)
{
  skater_msgs::FollowScriptResult res;
  uint32_t id = 0, knots = 0;
  double duration = 0.0;
  std::string err = load_(goal->script, id, duration, knots);
  if (err.empty())
    err = run_(goal->start_time, id);
  if (!err.empty())
  {
    progress_.refused(err);
    res.message = err;
    server_->setAborted(res, err);  // refused before anything moved
    return;
  }
  ROS_INFO("follow_script: script %u: %.3f s, %u knots", id, duration, knots);
  res.script_id = id;
  res.duration = duration;
  const ros::WallDuration period(1.0 / feedback_rate_);
  for (;;)
  {
    const ProgressReport p = progress_.snapshot();
    const RunOutcome o = runOutcome(id, p);
    // every pass reports, the first at once: a goal gets feedback however fast the run ends
    skater_msgs::FollowScriptFeedback fb;
    fb.progress = toMsg(p);
    server_->publishFeedback(fb);
    if (o != RunOutcome::kReplaced)  // the report is this run's
      copyTrackingSummary(p, res);
    if (o == RunOutcome::kSucceeded)
    {
      res.success = true;
      res.message = "done";
      server_->setSucceeded(res, res.message);
      return;
    }
    if (o != RunOutcome::kPending)
    {
      res.message = o == RunOutcome::kAborted ? p.message :
                                                "another script was loaded meanwhile (script " +
                                                    std::to_string(p.script_id) + "): " + p.message;
      server_->setAborted(res, res.message);
      return;
    }
    if (server_->isPreemptRequested() || !running_ || !ros::ok())
    {
      Request r;
      r.type = Request::kAbort;
      const Reply rep = client_.call(r);
      progress_.abort("preempted");
      res.message = rep.ok() ? "preempted: run aborted, holding" : "preempted; abort: " + rep.text();
      server_->setPreempted(res, res.message);
      return;
    }
    period.sleep();
  }
}

}  // namespace skater_driver
