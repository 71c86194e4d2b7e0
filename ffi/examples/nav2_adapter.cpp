// nav2_adapter.cpp: the adapter driven as nav2's controller server drives a controller plugin:
// configure, activate, setPlan with a dense path (as a global planner gives it: a pose every
// 5 cm, orientations left at the identity but the goal's), computeVelocityCommands at 20 Hz
// (nav2's default controller_frequency) on the robot's pose, setSpeedLimit mid-run (50 %, then
// 0.15 m/s, then lifted, as a speed filter would), until the goal checker reports arrival.
// The robot is simulated with the library's exact motion. Every cycle is printed:
//
//     k t x y theta v omega index phase
//
// each number in the 17-significant-digit form (%.17g), which reads back to the same double.
#include <cmath>
#include <cstdio>

#include "sordalen_nav2.hpp"

namespace nav = sordalen::nav2;

// The controller frequency [Hz] and the stamps of its cycles: k·50 ms.
constexpr int kRate = 20;
constexpr long long kPeriodNs = 1000000000LL / kRate;

nav::Time stamp(long long k) {
    const long long ns = k * kPeriodNs;
    nav::Time t;
    t.sec = static_cast<int32_t>(ns / 1000000000LL);
    t.nanosec = static_cast<uint32_t>(ns % 1000000000LL);
    return t;
}

// The plan: an S-bend from (0, 0) to (4, 1), y = (1 − cos(π x/4))/2, a pose every 5 cm of x,
// arriving with the bend's final heading 0.
nav::Path plan() {
    nav::Path path;
    path.header.frame_id = "map";
    const double pi = 3.141592653589793;
    for (int i = 0; i <= 80; ++i) {
        nav::PoseStamped p;
        p.header.frame_id = "map";
        p.pose.position.x = 0.05 * i;
        p.pose.position.y = 0.5 * (1.0 - std::cos(pi * p.pose.position.x / 4.0));
        path.poses.push_back(p);  // orientation: the identity, as NavFn leaves it
    }
    path.poses.back().pose.orientation = nav::quaternion(0.0);
    return path;
}

int main() {
    nav::Parameters parameters;
    // r_min 0.5 m, 0.4 m/s, γ = k = 2; the legs resolved for 20 Hz: ε ≥ 2·h·v = 0.04 m.
    parameters.planner = sordalen::default_planner(0.5, 0.4, 2.0, 2.0);
    parameters.planner.rate = kRate;
    parameters.planner.eps = 0.05;

    nav::Controller controller;
    controller.configure(parameters);
    controller.activate();
    const nav::Path path = plan();
    controller.setPlan(path);
    std::fprintf(stderr, "plan: %zu poses, %zu pieces, deviation %.3g m\n",
                 controller.fitReport().input, controller.fitReport().pieces,
                 controller.fitReport().max_deviation);
    nav::ArrivalGoalChecker goal_checker(controller);

    SordalenPose q{0.0, 0.0, 0.0};
    nav::Twist velocity;
    const double h = 1.0 / kRate;
    for (long long k = 0; k < 600LL * kRate; ++k) {
        if (k == 100) controller.setSpeedLimit(50.0, true);   // 50 % from t = 5 s
        if (k == 200) controller.setSpeedLimit(0.15, false);  // 0.15 m/s from t = 10 s
        if (k == 300) controller.setSpeedLimit(0.0, false);   // lifted at t = 15 s
        nav::PoseStamped pose;
        pose.header.stamp = stamp(k);
        pose.header.frame_id = "odom";
        pose.pose.position.x = q.x;
        pose.pose.position.y = q.y;
        pose.pose.orientation = nav::quaternion(q.theta);
        const nav::TwistStamped cmd = controller.computeVelocityCommands(pose, velocity, &goal_checker);
        const SordalenStep& step = controller.lastStep();
        std::printf("%lld %.17g %.17g %.17g %.17g %.17g %.17g %zu %d\n", k,
                    nav::seconds(pose.header.stamp), q.x, q.y, nav::yaw(pose.pose.orientation),
                    cmd.twist.linear.x, cmd.twist.angular.z, step.index,
                    static_cast<int>(step.phase));
        velocity = cmd.twist;
        q = sordalen::advance(q, SordalenCommand{cmd.twist.linear.x, cmd.twist.angular.z}, h);
        if (goal_checker.isGoalReached(pose.pose, controller.goal(), velocity)) {
            controller.deactivate();
            controller.cleanup();
            return 0;
        }
    }
    std::fprintf(stderr, "not arrived after 600 s\n");
    return 1;
}
