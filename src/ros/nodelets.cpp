// sim_node and policy_node as nodelets (copycat_imitation/SimNodelet, .../PolicyNodelet), to
// run the control loop in one manager process: see nodes.h and docs/ros.md.
#include <nodelet/nodelet.h>

#include <pluginlib/class_list_macros.hpp>
#include <thread>

#include "copycat_ros/node_params.h"
#include "copycat_ros/nodes.h"

namespace copycat_ros {

class SimNodelet : public nodelet::Nodelet {
 public:
  ~SimNodelet() override {
    if (node_) node_->Stop();
    if (thread_.joinable()) thread_.join();
  }

 private:
  void onInit() override {
    try {
      node_ = SimNode::Create(getNodeHandle(), getPrivateNodeHandle());
    } catch (const std::exception& e) {  // bad parameters: say so in the manager, fail the load
      NODELET_FATAL("%s: %s", getName().c_str(), e.what());
      throw;
    }
    int priority = 0;
    getPrivateNodeHandle().param("realtime_priority", priority, 0);
    thread_ = std::thread([this, priority] {  // the stepping thread
      SetRealtimePriority(priority, getName().c_str());
      try {
        node_->Run(/*standalone=*/false);
      } catch (const std::exception& e) {
        NODELET_FATAL("%s: %s", getName().c_str(), e.what());
      }
    });
  }
  std::unique_ptr<SimNode> node_;
  std::thread thread_;
};

class PolicyNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    try {
      node_ = PolicyNode::Create(getNodeHandle(), getPrivateNodeHandle());
    } catch (const std::exception& e) {  // as SimNodelet
      NODELET_FATAL("%s: %s", getName().c_str(), e.what());
      throw;
    }
  }
  std::unique_ptr<PolicyNode> node_;
};

}  // namespace copycat_ros

PLUGINLIB_EXPORT_CLASS(copycat_ros::SimNodelet, nodelet::Nodelet)
PLUGINLIB_EXPORT_CLASS(copycat_ros::PolicyNodelet, nodelet::Nodelet)
