// The driver's FollowScript action (~follow_script, doc/driver.md): a script as the goal, its
// progress as feedback, the run's tracking summary as the result; preemptable. The loading,
// starting and aborting are the node's (the same as its services); whether the run succeeded is
// runOutcome's (progress.h).
#pragma once

#include "skater_driver/loop_client.h"
#include "skater_driver/progress.h"

#include <actionlib/server/simple_action_server.h>
#include <ros/ros.h>
#include <skater_msgs/FollowScriptAction.h>

#include <atomic>
#include <functional>
#include <memory>
#include <string>

namespace skater_driver
{
class FollowScriptServer
{
public:
  /// Validates and keeps a script: "" or why not (the node's load_script).
  using Load =
      std::function<std::string(const skater_msgs::JointScript&, uint32_t& id, double& duration, uint32_t& knots)>;
  /// Runs the loaded script at a ROS time (zero: now): "" or why not (the node's run_script).
  using Run = std::function<std::string(const ros::Time& start, uint32_t& id)>;

  /// Serves `name` under pnh; feedback every 1/feedback_rate s of wall time; a goal in progress
  /// ends as preempted once `running` is false. Not started until start().
  FollowScriptServer(ros::NodeHandle& pnh, const std::string& name, Load load, Run run, ProgressTracker& progress,
                     LoopClient& client, double feedback_rate, const std::atomic<bool>& running);
  void start();
  /// Ends a goal in progress (after `running` went false) and stops serving.
  void shutdown();

private:
  using Server = actionlib::SimpleActionServer<skater_msgs::FollowScriptAction>;
  void execute(const skater_msgs::FollowScriptGoalConstPtr& goal);

  Load load_;
  Run run_;
  ProgressTracker& progress_;
  LoopClient& client_;
  double feedback_rate_;
  const std::atomic<bool>& running_;
  std::unique_ptr<Server> server_;
};

}  // namespace skater_driver
