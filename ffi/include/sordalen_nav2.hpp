// sordalen_nav2.hpp: an adapter whose methods mirror the nav2 controller plugin interface
// (nav2_core::Controller: configure, activate, deactivate, cleanup, setPlan,
// computeVelocityCommands, setSpeedLimit) over plain structs shaped like the geometry_msgs and
// nav_msgs messages it takes, with no ROS dependency. A nav2 plugin holds one
// sordalen::nav2::Controller, copies the fields of the ROS messages into these structs, and
// copies the TwistStamped back. Header-only, C++17, on sordalen.hpp.
#ifndef SORDALEN_NAV2_HPP
#define SORDALEN_NAV2_HPP

#include "sordalen.hpp"

#include <cmath>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace sordalen {
namespace nav2 {

/// builtin_interfaces/Time.
struct Time {
    int32_t sec = 0;
    uint32_t nanosec = 0;
};
/// std_msgs/Header.
struct Header {
    Time stamp;
    std::string frame_id;
};
/// geometry_msgs/Point.
struct Point {
    double x = 0.0, y = 0.0, z = 0.0;
};
/// geometry_msgs/Quaternion (the identity by default, as in ROS).
struct Quaternion {
    double x = 0.0, y = 0.0, z = 0.0, w = 1.0;
};
/// geometry_msgs/Pose.
struct Pose {
    Point position;
    Quaternion orientation;
};
/// geometry_msgs/PoseStamped.
struct PoseStamped {
    Header header;
    Pose pose;
};
/// geometry_msgs/Vector3.
struct Vector3 {
    double x = 0.0, y = 0.0, z = 0.0;
};
/// geometry_msgs/Twist.
struct Twist {
    Vector3 linear;
    Vector3 angular;
};
/// geometry_msgs/TwistStamped.
struct TwistStamped {
    Header header;
    Twist twist;
};
/// nav_msgs/Path.
struct Path {
    Header header;
    std::vector<PoseStamped> poses;
};

/// The shape of nav2_core::GoalChecker: whether the goal is reached.
class GoalChecker {
public:
    virtual ~GoalChecker() = default;
    virtual bool isGoalReached(const Pose& query_pose, const Pose& goal_pose,
                               const Twist& velocity) = 0;
};

/// What nav2_core::ControllerException is: a failure of computeVelocityCommands (no plan, not
/// active, a rejected pose).
class ControllerException : public std::runtime_error {
public:
    explicit ControllerException(const std::string& what) : std::runtime_error(what) {}
};

/// The seconds of a stamp: sec + nanosec·1e-9.
inline double seconds(const Time& t) {
    return static_cast<double>(t.sec) + static_cast<double>(t.nanosec) * 1e-9;
}

/// The yaw of a quaternion (rad): atan2(2(wz + xy), 1 − 2(y² + z²)), tf2::getYaw's formula.
inline double yaw(const Quaternion& q) {
    return std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
}

/// The quaternion of a yaw (rad) about z.
inline Quaternion quaternion(double yaw) {
    Quaternion q;
    q.z = std::sin(yaw / 2.0);
    q.w = std::cos(yaw / 2.0);
    return q;
}

/// The settings that configure() reads (the plugin's ROS parameters would fill them).
struct Parameters {
    /// The route planner: r_min, v_cruise, the gains and the defaults of the others. Its `rate`
    /// should be the controller frequency (nav2's controller_frequency, 20 Hz by default), its
    /// `eps` at least 2·v_cruise/rate so that a waypoint is resolved at that rate.
    SordalenPlanner planner = default_planner(0.5, 0.4, 2.0, 2.0);
    /// The fit of the dense plan.
    SordalenFit fit = default_fit();
    /// The sequencer's settings.
    SordalenConfig config = default_config();
    /// The actuator limits (zero fields: none).
    SordalenLimits limits{};
    /// Whether the orientations of the plan's inner poses are passed to the fit. Many global
    /// planners leave them at the identity, so by default only the last pose's orientation (the
    /// goal's) is used, and the others are derived from the positions.
    bool use_path_orientations = false;
};

/// The adapter: a sordalen sequencer behind the nav2 controller interface.
class Controller {
public:
    /// nav2: configure(parent, name, tf, costmap_ros). Reads the settings; checks the ABI.
    void configure(const Parameters& parameters) {
        check_abi_version();
        parameters_ = parameters;
        configured_ = true;
    }
    /// nav2: activate().
    void activate() {
        if (!configured_) throw ControllerException("activate before configure");
        active_ = true;
    }
    /// nav2: deactivate(). computeVelocityCommands throws until activate().
    void deactivate() { active_ = false; }
    /// nav2: cleanup(). Drops the plan and the sequencer.
    void cleanup() {
        active_ = false;
        sequencer_.reset();
        plan_.clear();
        start_.reset();
    }

    /// nav2: setPlan(path). The plan's poses are fitted (Path::fit) and a new sequencer starts
    /// on the fitted path, its clock at the stamp of the next computeVelocityCommands. A plan
    /// with the same poses as the current one is ignored; any other restarts the sequencer from
    /// its first waypoint, from rest. The speed limit in force carries over.
    void setPlan(const Path& path) {
        std::vector<SordalenDensePose> dense;
        dense.reserve(path.poses.size());
        for (std::size_t i = 0; i < path.poses.size(); ++i) {
            const Pose& p = path.poses[i].pose;
            SordalenDensePose d{};
            d.x = p.position.x;
            d.y = p.position.y;
            const bool last = i + 1 == path.poses.size();
            const Quaternion& o = p.orientation;
            const bool valid = o.x != 0.0 || o.y != 0.0 || o.z != 0.0 || o.w != 0.0;
            if (valid && (last || parameters_.use_path_orientations)) {
                d.theta = yaw(o);
                d.has_theta = true;
            }
            dense.push_back(d);
        }
        if (sequencer_ && same(dense, plan_)) return;
        sordalen::Path fitted =
            sordalen::Path::fit(parameters_.planner, dense, parameters_.fit, &report_);
        Sequencer next(fitted, &parameters_.config, &parameters_.limits);
        if (speed_limit_) next.set_speed_limit(speed_limit_->first, speed_limit_->second);
        sequencer_.emplace(std::move(next));
        goal_ = path.poses.back().pose;
        plan_ = std::move(dense);
        start_.reset();
    }

    /// nav2: computeVelocityCommands(pose, velocity, goal_checker). The command for the robot's
    /// pose at its stamp: t is the stamp's seconds less those of the first call after setPlan.
    /// `velocity` is not used (the sequencer keeps its own last command) and `goal_checker` is
    /// not consulted: ArrivalGoalChecker reports the sequencer's latched arrival.
    TwistStamped computeVelocityCommands(const PoseStamped& pose, const Twist& velocity,
                                         GoalChecker* goal_checker) {
        (void)velocity;
        (void)goal_checker;
        if (!active_) throw ControllerException("computeVelocityCommands while not active");
        if (!sequencer_) throw ControllerException("computeVelocityCommands before setPlan");
        if (!start_) start_ = seconds(pose.header.stamp);
        const double t = seconds(pose.header.stamp) - *start_;
        SordalenStep step;
        try {
            step = sequencer_->step(t, pose.pose.position.x, pose.pose.position.y,
                                    yaw(pose.pose.orientation));
        } catch (const Error& e) {
            throw ControllerException(e.what());
        }
        last_step_ = step;
        TwistStamped cmd;
        cmd.header = pose.header;
        cmd.twist.linear.x = step.v;
        cmd.twist.angular.z = step.omega;
        return cmd;
    }

    /// nav2: setSpeedLimit(speed_limit, percentage). 0 (nav2's NO_SPEED_LIMIT) lifts the
    /// limit; with `percentage` the limit is a percentage of the speeds (in (0, 100]), else a
    /// speed in m/s. Ramped in by the sequencer (no jump in v).
    void setSpeedLimit(const double& speed_limit, const bool& percentage) {
        std::pair<SordalenSpeedLimit, double> limit{SORDALEN_SPEED_LIMIT_NONE, 0.0};
        if (speed_limit != 0.0) {
            limit = percentage ? std::make_pair(SORDALEN_SPEED_LIMIT_FRACTION, speed_limit / 100.0)
                               : std::make_pair(SORDALEN_SPEED_LIMIT_ABSOLUTE, speed_limit);
        }
        if (sequencer_) sequencer_->set_speed_limit(limit.first, limit.second);
        speed_limit_ = limit;
    }

    /// Whether the sequencer has arrived at the plan's goal (latched).
    bool arrived() const { return sequencer_ && sequencer_->arrived(); }
    /// The last pose of the plan.
    const Pose& goal() const { return goal_; }
    /// What the fit of the last plan did.
    const SordalenFitReport& fitReport() const { return report_; }
    /// What the last computeVelocityCommands decided (index, phase, a, α).
    const SordalenStep& lastStep() const { return last_step_; }

private:
    static bool same(const std::vector<SordalenDensePose>& a,
                     const std::vector<SordalenDensePose>& b) {
        if (a.size() != b.size()) return false;
        for (std::size_t i = 0; i < a.size(); ++i) {
            if (a[i].x != b[i].x || a[i].y != b[i].y || a[i].has_theta != b[i].has_theta ||
                (a[i].has_theta && a[i].theta != b[i].theta))
                return false;
        }
        return true;
    }

    Parameters parameters_;
    bool configured_ = false;
    bool active_ = false;
    std::optional<Sequencer> sequencer_;
    std::vector<SordalenDensePose> plan_;
    std::optional<double> start_;
    std::optional<std::pair<SordalenSpeedLimit, double>> speed_limit_;
    Pose goal_;
    SordalenFitReport report_{};
    SordalenStep last_step_{};
};

/// A goal checker that reports the adapter's latched arrival (the sequencer's own arrival
/// tolerances decide it, not nav2's xy_goal_tolerance).
class ArrivalGoalChecker : public GoalChecker {
public:
    explicit ArrivalGoalChecker(const Controller& controller) : controller_(controller) {}
    bool isGoalReached(const Pose&, const Pose&, const Twist&) override {
        return controller_.arrived();
    }

private:
    const Controller& controller_;
};

}  // namespace nav2
}  // namespace sordalen

#endif  // SORDALEN_NAV2_HPP
