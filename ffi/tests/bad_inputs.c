/* bad_inputs.c: the C test of the boundary's bad inputs (proofs/ffi.md §1, §3). Each bad call
 * must return its status code, leave its out-pointer untouched, and set a message that names
 * the function and the argument, field, waypoint or route pose at fault. Exits 0 when every
 * check holds, else prints the failed ones and exits 1. A handle used after its _free is the
 * caller's error (undefined behaviour) and is not exercised. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "sordalen.h"

static int failures = 0;

/* Checks that `status` is `expected` and that the last error contains `needle`. */
static void expect(const char *what, SordalenStatus status, SordalenStatus expected,
                   const char *needle) {
    const char *message = sordalen_last_error();
    if (status != expected) {
        printf("FAIL %s: status %d, expected %d (%s)\n", what, (int)status, (int)expected, message);
        ++failures;
    } else if (needle != NULL && strstr(message, needle) == NULL) {
        printf("FAIL %s: message \"%s\" lacks \"%s\"\n", what, message, needle);
        ++failures;
    }
}

static void expect_true(const char *what, int ok) {
    if (!ok) {
        printf("FAIL %s\n", what);
        ++failures;
    }
}

int main(void) {
    const double half_pi = 1.5707963267948966;
    SordalenWaypoint legs[2] = {{1.0, 1.0, half_pi, 0.0, 0.001, 0.0},
                                {1.0, 2.0, half_pi, 0.5, 0.01, 0.0}};
    const SordalenPose goal = {2.0, 3.0, 0.0};
    SordalenPath *const sentinel = (SordalenPath *)&failures; /* never dereferenced */

    expect_true("abi version", sordalen_abi_version() == SORDALEN_ABI_VERSION);
    expect_true("no message before any error", strcmp(sordalen_last_error(), "") == 0);

    /* Paths: null pointers, a zero length, NaN, infinity, a bad value, bad gains. */
    SordalenPath *path = sentinel;
    expect("path: null out", sordalen_path_new(legs, 2, &goal, 2.0, 2.0, NULL),
           SORDALEN_STATUS_NULL_POINTER, "sordalen_path_new: out is a null pointer");
    expect("path: null waypoints", sordalen_path_new(NULL, 2, &goal, 2.0, 2.0, &path),
           SORDALEN_STATUS_NULL_POINTER, "waypoints is a null pointer");
    expect("path: null goal", sordalen_path_new(legs, 2, NULL, 2.0, 2.0, &path),
           SORDALEN_STATUS_NULL_POINTER, "goal is a null pointer");
    expect("path: zero length", sordalen_path_new(legs, 0, &goal, 2.0, 2.0, &path),
           SORDALEN_STATUS_PATH, "a path needs at least two poses, got 1");
    expect("path: zero length, null array", sordalen_path_new(NULL, 0, &goal, 2.0, 2.0, &path),
           SORDALEN_STATUS_PATH, "a path needs at least two poses, got 1");
    legs[1].eps = NAN;
    expect("path: NaN eps", sordalen_path_new(legs, 2, &goal, 2.0, 2.0, &path),
           SORDALEN_STATUS_PATH, "waypoint 2: eps is not finite (NaN)");
    legs[1].eps = 0.01;
    legs[0].y = INFINITY;
    expect("path: infinite y", sordalen_path_new(legs, 2, &goal, 2.0, 2.0, &path),
           SORDALEN_STATUS_PATH, "waypoint 1: y is not finite (inf)");
    legs[0].y = 1.0;
    legs[1].eps = -0.5;
    expect("path: negative eps", sordalen_path_new(legs, 2, &goal, 2.0, 2.0, &path),
           SORDALEN_STATUS_PATH, "waypoint 2: accuracy eps must be > 0, got -0.5");
    legs[1].eps = 0.01;
    expect("path: NaN gain", sordalen_path_new(legs, 2, &goal, NAN, 2.0, &path),
           SORDALEN_STATUS_GAINS, "gain gamma must be finite and > 0, got NaN");
    expect("path: zero gain k", sordalen_path_new(legs, 2, &goal, 2.0, 0.0, &path),
           SORDALEN_STATUS_GAINS, "gain k must be finite and > 0, got 0");
    const SordalenPose bad_goal = {2.0, NAN, 0.0};
    expect("path: NaN goal", sordalen_path_new(legs, 2, &bad_goal, 2.0, 2.0, &path),
           SORDALEN_STATUS_PATH, "waypoint 3: y is not finite (NaN)");
    expect_true("path: out untouched on errors", path == sentinel);

    /* Copying the message into a buffer. */
    char small[8];
    size_t needed = 0;
    expect_true("copy: too small",
                sordalen_last_error_copy(small, sizeof small, &needed) ==
                    SORDALEN_STATUS_BUFFER_TOO_SMALL);
    expect_true("copy: needed", needed == strlen(sordalen_last_error()) + 1);
    char big[256];
    expect_true("copy: fits", sordalen_last_error_copy(big, sizeof big, NULL) == SORDALEN_STATUS_OK &&
                                  strcmp(big, sordalen_last_error()) == 0);
    expect_true("copy: null buffer",
                sordalen_last_error_copy(NULL, 16, NULL) == SORDALEN_STATUS_NULL_POINTER);

    /* A good path, then the sequencer's bad inputs. */
    expect("path: good", sordalen_path_new(legs, 2, &goal, 2.0, 2.0, &path), SORDALEN_STATUS_OK,
           NULL);
    size_t n = 0;
    expect("path: len", sordalen_path_len(path, &n), SORDALEN_STATUS_OK, NULL);
    expect_true("path: len is 3", n == 3);
    SordalenWaypoint w;
    expect("path: waypoint 0", sordalen_path_waypoint(path, 0, &w),
           SORDALEN_STATUS_INVALID_ARGUMENT, "i: 0 is not a pose of the path (1 to 3)");
    expect("path: waypoint 4", sordalen_path_waypoint(path, 4, &w),
           SORDALEN_STATUS_INVALID_ARGUMENT, "i: 4 is not a pose of the path (1 to 3)");

    SordalenSequencer *seq = (SordalenSequencer *)&failures;
    SordalenConfig config;
    expect("config: null", sordalen_config_default(NULL), SORDALEN_STATUS_NULL_POINTER,
           "sordalen_config_default: out is a null pointer");
    sordalen_config_default(&config);
    config.terminal = 7;
    expect("sequencer: bad enum", sordalen_sequencer_new(path, &config, NULL, &seq),
           SORDALEN_STATUS_INVALID_ARGUMENT, "config.terminal: 7 is not 0 (cruise) or 1 (eq24)");
    sordalen_config_default(&config);
    config.overrun = -1.0;
    expect("sequencer: negative overrun", sordalen_sequencer_new(path, &config, NULL, &seq),
           SORDALEN_STATUS_CONFIG, "sequencer setting overrun = -1");
    sordalen_config_default(&config);
    config.arrival_distance = NAN;
    expect("sequencer: NaN arrival distance", sordalen_sequencer_new(path, &config, NULL, &seq),
           SORDALEN_STATUS_CONFIG, "sequencer setting arrival_distance = NaN");
    const SordalenLimits bad_limits = {NAN, 0.0, 0.0, 0.0};
    expect("sequencer: NaN v_max", sordalen_sequencer_new(path, NULL, &bad_limits, &seq),
           SORDALEN_STATUS_LIMITS, "limit v_max must be finite and > 0, got NaN");
    const SordalenLimits negative = {0.0, 0.0, -1.0, 0.0};
    expect("sequencer: negative accel_max", sordalen_sequencer_new(path, NULL, &negative, &seq),
           SORDALEN_STATUS_LIMITS, "limit accel_max must be finite and > 0, got -1");
    expect("sequencer: null path", sordalen_sequencer_new(NULL, NULL, NULL, &seq),
           SORDALEN_STATUS_NULL_POINTER, "path is a null pointer");
    expect_true("sequencer: out untouched on errors", seq == (SordalenSequencer *)&failures);
    expect("sequencer: good", sordalen_sequencer_new(path, NULL, NULL, &seq), SORDALEN_STATUS_OK,
           NULL);
    sordalen_path_free(path);

    SordalenStep step;
    step.index = 12345;
    expect("step: NaN x", sordalen_sequencer_step(seq, 0.0, NAN, 0.0, 0.0, &step),
           SORDALEN_STATUS_NOT_FINITE, "sordalen_sequencer_step: x is not finite (NaN)");
    expect("step: infinite t", sordalen_sequencer_step(seq, INFINITY, 0.0, 0.0, 0.0, &step),
           SORDALEN_STATUS_NOT_FINITE, "t is not finite (inf)");
    expect("step: -infinite theta", sordalen_sequencer_step(seq, 0.0, 0.0, 0.0, -INFINITY, &step),
           SORDALEN_STATUS_NOT_FINITE, "theta is not finite (-inf)");
    expect("step: null out", sordalen_sequencer_step(seq, 0.0, 0.0, 0.0, 0.0, NULL),
           SORDALEN_STATUS_NULL_POINTER, "out is a null pointer");
    expect("step: null handle", sordalen_sequencer_step(NULL, 0.0, 0.0, 0.0, 0.0, &step),
           SORDALEN_STATUS_NULL_POINTER, "seq is a null pointer");
    expect_true("step: out untouched on errors", step.index == 12345);
    expect("step: good", sordalen_sequencer_step(seq, 0.0, 0.9, 0.9, 0.5, &step),
           SORDALEN_STATUS_OK, NULL);
    expect_true("step: index 1", step.index == 1 && step.phase == SORDALEN_PHASE_START);
    expect("reengage: NaN t", sordalen_sequencer_reengage(seq, NAN), SORDALEN_STATUS_NOT_FINITE,
           "sordalen_sequencer_reengage: t is not finite (NaN)");
    bool arrived = true;
    expect("arrived: null out", sordalen_sequencer_arrived(seq, NULL),
           SORDALEN_STATUS_NULL_POINTER, "out is a null pointer");
    expect("arrived", sordalen_sequencer_arrived(seq, &arrived), SORDALEN_STATUS_OK, NULL);
    expect_true("not arrived", !arrived);
    expect("speed limit: bad kind", sordalen_sequencer_set_speed_limit(seq, 7, 0.5),
           SORDALEN_STATUS_INVALID_ARGUMENT, "kind: 7 is not 0 (none), 1 (absolute) or 2 (fraction)");
    expect("speed limit: fraction above 1",
           sordalen_sequencer_set_speed_limit(seq, SORDALEN_SPEED_LIMIT_FRACTION, 1.5),
           SORDALEN_STATUS_LIMITS, "1.5");
    expect("speed limit: NaN speed",
           sordalen_sequencer_set_speed_limit(seq, SORDALEN_SPEED_LIMIT_ABSOLUTE, NAN),
           SORDALEN_STATUS_LIMITS, "NaN");
    expect("speed limit: good",
           sordalen_sequencer_set_speed_limit(seq, SORDALEN_SPEED_LIMIT_FRACTION, 0.5),
           SORDALEN_STATUS_OK, NULL);
    sordalen_sequencer_free(seq);

    /* Routes: too few poses, a NaN coordinate (0-based pose index), bad settings. */
    SordalenPlanner planner;
    expect("planner: zero r_min", sordalen_planner_default(0.0, 0.4, 2.0, 2.0, &planner),
           SORDALEN_STATUS_ROUTE, "planner setting r_min = 0 is out of range (> 0)");
    expect("planner: good", sordalen_planner_default(0.5, 0.4, 2.0, 2.0, &planner),
           SORDALEN_STATUS_OK, NULL);
    SordalenRoutePose route[2] = {{0.0, 0.0, 0.0, 0.0, false}, {2.0, 1.0, 1.5, 0.0, false}};
    path = sentinel;
    expect("route: one pose", sordalen_path_reeds_shepp(&planner, route, 1, &path),
           SORDALEN_STATUS_ROUTE, "a route needs at least two poses, got 1");
    expect("route: zero poses", sordalen_path_dubins(&planner, NULL, 0, &path),
           SORDALEN_STATUS_ROUTE, "a route needs at least two poses, got 0");
    route[1].y = NAN;
    expect("route: NaN y", sordalen_path_dubins(&planner, route, 2, &path), SORDALEN_STATUS_ROUTE,
           "route pose 1: y is not finite (NaN)");
    route[1].y = 1.0;
    planner.max_angle = 4.0;
    expect("route: bad max_angle", sordalen_path_dubins(&planner, route, 2, &path),
           SORDALEN_STATUS_ROUTE, "planner setting max_angle = 4 is out of range (in (0, pi))");
    planner.max_angle = half_pi;
    expect("route: null planner", sordalen_path_dubins(NULL, route, 2, &path),
           SORDALEN_STATUS_NULL_POINTER, "planner is a null pointer");
    SordalenDensePose dense[1] = {{0.0, 0.0, 0.0, false}};
    SordalenFit fit;
    sordalen_fit_default(&fit);
    fit.tolerance = -1.0;
    expect("fit: negative tolerance", sordalen_path_fit(&planner, dense, 1, &fit, &path, NULL),
           SORDALEN_STATUS_ROUTE, "tolerance");
    expect_true("route: out untouched on errors", path == sentinel);

    /* The point law. */
    SordalenPointLaw *law = NULL;
    const SordalenPose origin = {0.0, 0.0, 0.0};
    expect("point: null reference", sordalen_point_law_new(1.0, 1.0, NULL, NULL, &law),
           SORDALEN_STATUS_NULL_POINTER, "reference is a null pointer");
    const SordalenPose nan_reference = {0.0, 0.0, NAN};
    expect("point: NaN reference", sordalen_point_law_new(1.0, 1.0, &nan_reference, NULL, &law),
           SORDALEN_STATUS_NOT_FINITE, "reference.theta is not finite (NaN)");
    expect("point: good", sordalen_point_law_new(1.35, 4.6, &origin, NULL, &law),
           SORDALEN_STATUS_OK, NULL);
    expect("point: bad arrival", sordalen_point_law_set_arrival(law, 0.0, 1e-3),
           SORDALEN_STATUS_ARRIVAL, "arrival distance must be finite and > 0, got 0");
    SordalenCommand u;
    const SordalenPose nan_pose = {NAN, 0.0, 0.0};
    expect("point: NaN pose", sordalen_point_law_command(law, &nan_pose, &u),
           SORDALEN_STATUS_NOT_FINITE, "pose.x is not finite (NaN)");
    const SordalenPose behind = {-2.0, 0.0, 0.0};
    expect("point: command", sordalen_point_law_command(law, &behind, &u), SORDALEN_STATUS_OK,
           NULL);
    expect_true("point: command value", fabs(u.v - 2.7) < 1e-12 && u.omega == 0.0);
    expect("point: step NaN", sordalen_point_law_step(law, 0.0, 0.0, NAN, 0.0, &step),
           SORDALEN_STATUS_NOT_FINITE, "y is not finite (NaN)");
    sordalen_point_law_free(law);

    /* The motion. */
    SordalenPose q = origin;
    const SordalenCommand nan_command = {0.5, NAN};
    expect("advance: NaN omega", sordalen_pose_advance(&q, &nan_command, 0.1, &q),
           SORDALEN_STATUS_NOT_FINITE, "command.omega is not finite (NaN)");
    expect("advance: NaN h", sordalen_pose_advance(&q, &u, NAN, &q), SORDALEN_STATUS_NOT_FINITE,
           "h is not finite (NaN)");

    /* Every _free accepts null. */
    sordalen_path_free(NULL);
    sordalen_sequencer_free(NULL);
    sordalen_point_law_free(NULL);

    if (failures != 0) {
        printf("%d checks failed\n", failures);
        return 1;
    }
    printf("bad inputs: all checks passed\n");
    return 0;
}
