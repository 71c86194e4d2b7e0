// sordalen.hpp: a header-only C++17 wrapper of the C ABI in sordalen.h. Each handle is owned by
// a move-only class that frees it (RAII); each failed call throws sordalen::Error, carrying the
// status and the library's message (which names the argument, field, waypoint or route pose).
// The plain structs of sordalen.h (SordalenPose, SordalenWaypoint, ...) are used as they are.
#ifndef SORDALEN_HPP
#define SORDALEN_HPP

#include "sordalen.h"

#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace sordalen {

/// A failed call: its status and the message of sordalen_last_error().
class Error : public std::runtime_error {
public:
    Error(SordalenStatus status, const std::string& message)
        : std::runtime_error(message), status_(status) {}
    /// The status the call returned.
    SordalenStatus status() const noexcept { return status_; }

private:
    SordalenStatus status_;
};

/// Throws the Error of `status` unless it is SORDALEN_STATUS_OK.
inline void check(SordalenStatus status) {
    if (status != SORDALEN_STATUS_OK) {
        throw Error(status, sordalen_last_error());
    }
}

/// Throws unless the library linked has the ABI version of this header.
inline void check_abi_version() {
    if (sordalen_abi_version() != SORDALEN_ABI_VERSION) {
        throw Error(SORDALEN_STATUS_INVALID_ARGUMENT,
                    "libsordalen has ABI version " + std::to_string(sordalen_abi_version()) +
                        ", this header " + std::to_string(SORDALEN_ABI_VERSION));
    }
}

namespace detail {
struct PathFree {
    void operator()(SordalenPath* p) const noexcept { sordalen_path_free(p); }
};
struct SequencerFree {
    void operator()(SordalenSequencer* p) const noexcept { sordalen_sequencer_free(p); }
};
struct PointLawFree {
    void operator()(SordalenPointLaw* p) const noexcept { sordalen_point_law_free(p); }
};
}  // namespace detail

/// The default sequencer settings (Config::default).
inline SordalenConfig default_config() {
    SordalenConfig c;
    check(sordalen_config_default(&c));
    return c;
}

/// The paper's rules as printed (Config::paper).
inline SordalenConfig paper_config() {
    SordalenConfig c;
    check(sordalen_config_paper(&c));
    return c;
}

/// The planner settings of r_min, v_cruise and the gains, with the defaults of the others.
inline SordalenPlanner default_planner(double r_min, double v_cruise, double gamma, double k) {
    SordalenPlanner p;
    check(sordalen_planner_default(r_min, v_cruise, gamma, k, &p));
    return p;
}

/// The default fit settings.
inline SordalenFit default_fit() {
    SordalenFit f;
    check(sordalen_fit_default(&f));
    return f;
}

/// The pose reached from `pose` holding `command` for `h` seconds (Pose::advance).
inline SordalenPose advance(const SordalenPose& pose, const SordalenCommand& command, double h) {
    SordalenPose out;
    check(sordalen_pose_advance(&pose, &command, h, &out));
    return out;
}

/// A validated path (it owns its handle).
class Path {
public:
    /// The path through `waypoints` (p_1..p_{n-1}) to `goal`, validated for the gains.
    static Path from_waypoints(const std::vector<SordalenWaypoint>& waypoints,
                               const SordalenPose& goal, double gamma, double k) {
        SordalenPath* p = nullptr;
        check(sordalen_path_new(waypoints.data(), waypoints.size(), &goal, gamma, k, &p));
        return Path(p);
    }
    /// The shortest forward-only route through `poses`.
    static Path dubins(const SordalenPlanner& planner,
                       const std::vector<SordalenRoutePose>& poses) {
        SordalenPath* p = nullptr;
        check(sordalen_path_dubins(&planner, poses.data(), poses.size(), &p));
        return Path(p);
    }
    /// The shortest forwards-and-reversing route through `poses`.
    static Path reeds_shepp(const SordalenPlanner& planner,
                            const std::vector<SordalenRoutePose>& poses) {
        SordalenPath* p = nullptr;
        check(sordalen_path_reeds_shepp(&planner, poses.data(), poses.size(), &p));
        return Path(p);
    }
    /// The dense poses fitted with lines and arcs and cut into legs; what the fit did goes to
    /// `report` when it is not null.
    static Path fit(const SordalenPlanner& planner, const std::vector<SordalenDensePose>& poses,
                    const SordalenFit& settings, SordalenFitReport* report = nullptr) {
        SordalenPath* p = nullptr;
        check(sordalen_path_fit(&planner, poses.data(), poses.size(), &settings, &p, report));
        return Path(p);
    }
    /// n, the number of poses (waypoints and goal).
    std::size_t size() const {
        std::size_t n = 0;
        check(sordalen_path_len(handle_.get(), &n));
        return n;
    }
    /// p_i, 1-based (p_n the goal, with speed, accuracy and stand-still 0).
    SordalenWaypoint waypoint(std::size_t i) const {
        SordalenWaypoint w;
        check(sordalen_path_waypoint(handle_.get(), i, &w));
        return w;
    }
    /// The C handle, still owned by this object.
    const SordalenPath* get() const noexcept { return handle_.get(); }

private:
    explicit Path(SordalenPath* p) : handle_(p) {}
    std::unique_ptr<SordalenPath, detail::PathFree> handle_;
};

/// The path-following sequencer on a copy of a path.
class Sequencer {
public:
    /// The sequencer on a copy of `path`, with `config` and `limits` (null: defaults, none).
    explicit Sequencer(const Path& path, const SordalenConfig* config = nullptr,
                       const SordalenLimits* limits = nullptr) {
        SordalenSequencer* s = nullptr;
        check(sordalen_sequencer_new(path.get(), config, limits, &s));
        handle_.reset(s);
    }
    /// One step at time t and the measured pose.
    SordalenStep step(double t, double x, double y, double theta) {
        SordalenStep out;
        check(sordalen_sequencer_step(handle_.get(), t, x, y, theta, &out));
        return out;
    }
    /// Whether it has arrived (latched until reengage).
    bool arrived() const {
        bool out = false;
        check(sordalen_sequencer_arrived(handle_.get(), &out));
        return out;
    }
    /// The goal p_n.
    SordalenPose goal() const {
        SordalenPose out;
        check(sordalen_sequencer_goal(handle_.get(), &out));
        return out;
    }
    /// Drives to p_n again from time t.
    void reengage(double t) { check(sordalen_sequencer_reengage(handle_.get(), t)); }
    /// Sets the speed limit (SordalenSpeedLimit: NONE, ABSOLUTE m/s, FRACTION in (0, 1]).
    void set_speed_limit(SordalenSpeedLimit kind, double value) {
        check(sordalen_sequencer_set_speed_limit(handle_.get(), static_cast<uint32_t>(kind),
                                                 value));
    }
    /// The C handle, still owned by this object.
    SordalenSequencer* get() noexcept { return handle_.get(); }

private:
    std::unique_ptr<SordalenSequencer, detail::SequencerFree> handle_;
};

/// The point law to one pose, stepped as a controller.
class PointLaw {
public:
    /// The law with the gains towards `reference`, under `limits` (null: none).
    PointLaw(double gamma, double k, const SordalenPose& reference,
             const SordalenLimits* limits = nullptr) {
        SordalenPointLaw* p = nullptr;
        check(sordalen_point_law_new(gamma, k, &reference, limits, &p));
        handle_.reset(p);
    }
    /// Sets the arrival tolerances (m, rad); the controller starts again from rest.
    void set_arrival(double distance, double heading) {
        check(sordalen_point_law_set_arrival(handle_.get(), distance, heading));
    }
    /// The stateless command at `pose`.
    SordalenCommand command(const SordalenPose& pose) const {
        SordalenCommand out;
        check(sordalen_point_law_command(handle_.get(), &pose, &out));
        return out;
    }
    /// One step at time t and the measured pose.
    SordalenStep step(double t, double x, double y, double theta) {
        SordalenStep out;
        check(sordalen_point_law_step(handle_.get(), t, x, y, theta, &out));
        return out;
    }
    /// Whether the last step was within both arrival tolerances.
    bool arrived() const {
        bool out = false;
        check(sordalen_point_law_arrived(handle_.get(), &out));
        return out;
    }

private:
    std::unique_ptr<SordalenPointLaw, detail::PointLawFree> handle_;
};

}  // namespace sordalen

#endif  // SORDALEN_HPP
