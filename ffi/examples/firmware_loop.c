/* firmware_loop.c: the sequencer in a fixed-rate loop, as firmware runs it: at every tick read
 * the pose, step, apply the command until the next tick. Here the cart is simulated with the
 * library's own exact motion (sordalen_pose_advance), and every tick is printed:
 *
 *     k t x y theta v omega index phase
 *
 * each number in the 17-significant-digit form (%.17g), which reads back to the same double.
 *
 *     firmware_loop [corridor|reeds_shepp|dense] [rate_hz]
 *
 * corridor: the paper's corridor (Fig. 5) from its waypoints, at 1 kHz by default;
 * reeds_shepp: a Reeds–Shepp route through three poses, reversing into the last;
 * dense: a dense pose list (an arc and a line every 2 cm) fitted with lines and arcs. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sordalen.h"

/* Prints the failed call's message and exits. */
static void check(SordalenStatus status, const char *what) {
    if (status != SORDALEN_STATUS_OK) {
        fprintf(stderr, "%s failed (status %d): %s\n", what, (int)status, sordalen_last_error());
        exit(1);
    }
}

static SordalenPath *corridor(SordalenPose *start) {
    const double half_pi = 1.5707963267948966;
    const SordalenWaypoint legs[5] = {
        {1.0, 1.0, half_pi, 0.0, 0.001, 0.0}, {1.0, 2.0, half_pi, 0.5, 0.01, 0.0},
        {2.0, 3.0, 0.0, 0.5, 0.01, 0.0},      {4.0, 3.0, 0.0, 0.5, 0.01, 0.0},
        {5.0, 2.0, -half_pi, 0.5, 0.01, 0.0},
    };
    const SordalenPose goal = {5.0, 1.0, -half_pi};
    SordalenPath *path = NULL;
    check(sordalen_path_new(legs, 5, &goal, 2.0, 2.0, &path), "sordalen_path_new");
    *start = (SordalenPose){0.9, 0.9, 0.5};
    return path;
}

static SordalenPath *reeds_shepp(SordalenPose *start) {
    SordalenPlanner planner;
    check(sordalen_planner_default(0.5, 0.4, 2.0, 2.0, &planner), "sordalen_planner_default");
    const SordalenRoutePose poses[3] = {
        {0.0, 0.0, 0.0, 0.0, false},
        {2.0, 1.0, 1.5, 0.0, false},
        {0.0, 1.0, 0.0, 0.0, false}, /* behind the previous pose: reached by reversing */
    };
    SordalenPath *path = NULL;
    check(sordalen_path_reeds_shepp(&planner, poses, 3, &path), "sordalen_path_reeds_shepp");
    *start = (SordalenPose){0.0, 0.0, 0.0};
    return path;
}

/* The dense poses: a quarter circle of radius 1 m from (0, 0) heading +x, then 1 m straight
 * up, every 2 cm, headings absent but the last. */
#define DENSE_ARC 79
#define DENSE_LINE 50
static SordalenPath *dense(SordalenPose *start) {
    SordalenPlanner planner;
    check(sordalen_planner_default(0.5, 0.4, 2.0, 2.0, &planner), "sordalen_planner_default");
    SordalenDensePose poses[DENSE_ARC + DENSE_LINE + 1];
    size_t n = 0;
    for (int i = 0; i < DENSE_ARC; ++i) {
        const double phi = 0.02 * i; /* arc length 0.02 i on the unit circle */
        poses[n++] = (SordalenDensePose){sin(phi), 1.0 - cos(phi), 0.0, false};
    }
    for (int i = 0; i <= DENSE_LINE; ++i) {
        poses[n++] = (SordalenDensePose){1.0, 1.0 + 0.02 * i, 0.0, false};
    }
    poses[n - 1].theta = 1.5707963267948966;
    poses[n - 1].has_theta = true;
    SordalenPath *path = NULL;
    SordalenFitReport report;
    check(sordalen_path_fit(&planner, poses, n, NULL, &path, &report), "sordalen_path_fit");
    fprintf(stderr, "dense: %zu poses, %zu pieces, deviation %.3g m\n", report.input,
            report.pieces, report.max_deviation);
    *start = (SordalenPose){0.0, 0.0, 0.0};
    return path;
}

int main(int argc, char **argv) {
    const char *which = argc > 1 ? argv[1] : "corridor";
    const double rate = argc > 2 ? atof(argv[2]) : 1000.0;
    if (sordalen_abi_version() != SORDALEN_ABI_VERSION) {
        fprintf(stderr, "libsordalen ABI %u, header %u\n", sordalen_abi_version(),
                SORDALEN_ABI_VERSION);
        return 1;
    }
    SordalenPose q;
    SordalenPath *path = NULL;
    if (strcmp(which, "corridor") == 0) {
        path = corridor(&q);
    } else if (strcmp(which, "reeds_shepp") == 0) {
        path = reeds_shepp(&q);
    } else if (strcmp(which, "dense") == 0) {
        path = dense(&q);
    } else {
        fprintf(stderr, "usage: firmware_loop [corridor|reeds_shepp|dense] [rate_hz]\n");
        return 2;
    }
    SordalenSequencer *seq = NULL;
    check(sordalen_sequencer_new(path, NULL, NULL, &seq), "sordalen_sequencer_new");
    sordalen_path_free(path); /* the sequencer holds its own copy */

    const double h = 1.0 / rate;
    const size_t ticks = (size_t)(300.0 * rate); /* give up after 300 s */
    bool arrived = false;
    for (size_t k = 0; k < ticks && !arrived; ++k) {
        const double t = (double)k * h;
        SordalenStep step;
        check(sordalen_sequencer_step(seq, t, q.x, q.y, q.theta, &step), "sordalen_sequencer_step");
        printf("%zu %.17g %.17g %.17g %.17g %.17g %.17g %zu %d\n", k, t, q.x, q.y, q.theta, step.v,
               step.omega, step.index, (int)step.phase);
        const SordalenCommand u = {step.v, step.omega};
        check(sordalen_pose_advance(&q, &u, h, &q), "sordalen_pose_advance");
        check(sordalen_sequencer_arrived(seq, &arrived), "sordalen_sequencer_arrived");
    }
    sordalen_sequencer_free(seq);
    if (!arrived) {
        fprintf(stderr, "%s: not arrived after 300 s\n", which);
        return 1;
    }
    return 0;
}
