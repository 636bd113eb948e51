// Script ownership across the loop's threads (script_store.h).
#include "skater_driver/script_store.h"

namespace skater_driver
{
uint32_t ScriptStore::load(std::unique_ptr<ScriptInterpolator> s)
{
  std::lock_guard<std::mutex> l(m_);
  loaded_.script = std::move(s);
  loaded_.id = next_id_++;
  return loaded_.id;
}

const ScriptInterpolator* ScriptStore::checkout(uint32_t& id)
{
  std::lock_guard<std::mutex> l(m_);
  if (!loaded_.script)
    return nullptr;
  const ScriptInterpolator* p = loaded_.script.get();
  id = loaded_.id;
  in_use_[p] = std::move(loaded_);
  loaded_ = Entry();
  return p;
}

bool ScriptStore::retire(const ScriptInterpolator* s)
{
  std::unique_ptr<ScriptInterpolator> freed;  // freed outside the lock
  {
    std::lock_guard<std::mutex> l(m_);
    const auto it = in_use_.find(s);
    if (it == in_use_.end())
      return false;
    freed = std::move(it->second.script);
    in_use_.erase(it);
  }
  return true;
}

bool ScriptStore::giveBack(const ScriptInterpolator* s)
{
  std::unique_ptr<ScriptInterpolator> freed;
  {
    std::lock_guard<std::mutex> l(m_);
    const auto it = in_use_.find(s);
    if (it == in_use_.end())
      return false;
    if (!loaded_.script)
      loaded_ = std::move(it->second);
    else
      freed = std::move(it->second.script);
    in_use_.erase(it);
  }
  return true;
}

bool ScriptStore::loaded(uint32_t* id) const
{
  std::lock_guard<std::mutex> l(m_);
  if (id)
    *id = loaded_.id;
  return loaded_.script != nullptr;
}

std::size_t ScriptStore::inUse() const
{
  std::lock_guard<std::mutex> l(m_);
  return in_use_.size();
}

bool ScriptStore::owns(const ScriptInterpolator* s) const
{
  std::lock_guard<std::mutex> l(m_);
  return (loaded_.script && loaded_.script.get() == s) || in_use_.count(s) != 0;
}

}  // namespace skater_driver
