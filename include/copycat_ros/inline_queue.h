// A callback queue that runs each callback at once, in the thread that queues it: for a
// subscription that is roscpp's network (poll) thread, right after the message is read.
//
// roscpp normally hands every message from its poll thread to a spinner thread through a
// CallbackQueue (a mutex, a condition variable and a wake-up). On a loaded 2-core machine
// that hand-off is a large part of an observation -> action round trip; running a short
// control callback (tens of microseconds) inline removes one wake-up per direction. The
// price: while the callback runs, the process reads no other socket, so only short
// callbacks belong here (the policy's act, the simulator's action latch).
#pragma once

#include <ros/callback_queue_interface.h>

#include <thread>

namespace copycat_ros {

class InlineCallbackQueue : public ros::CallbackQueueInterface {
 public:
  void addCallback(const ros::CallbackInterfacePtr& callback, uint64_t /*owner_id*/) override {
    // TryAgain: another thread is inside this subscription's callback right now (two
    // publishers delivering at once); wait for it rather than leave the message queued
    // until the next delivery. The same thread re-entering is not refused (recursive lock).
    while (callback->ready() && callback->call() == ros::CallbackInterface::TryAgain)
      std::this_thread::yield();
  }
  void removeByID(uint64_t /*owner_id*/) override {}
};

}  // namespace copycat_ros
