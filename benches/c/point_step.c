/*
 * The point law of Sørdalen and Canudas de Wit (1993), eqs. (2)-(15), as a C programmer would
 * transcribe it from the paper: in the paper's variable beta = y_e/x_e, with eq. (12) corrected
 * (1 - 1/beta^2 for the printed 1 - 2/beta^2, proofs/ERRATA.md §E1), the rotation of the error
 * frame computed once per reference, and nothing else: no scaling, no exact forms on the axes,
 * no saturation. It is the same arithmetic as `sordalen::literal::point_law`, and the yardstick of
 * the crate's own step (benches/vs_c.rs). It divides by zero on the y_e axis and at the origin.
 */
#include <math.h>

/* The reference pose q_r with cos and sin of theta_r. */
struct sordalen_c_frame {
    double x_r, y_r, theta_r, cos_r, sin_r;
};

/* A command u = (v, omega). */
struct sordalen_c_command {
    double v, omega;
};

/* Wraps a difference of two angles in (-pi, pi] to (-pi, pi]. */
static double wrap(double e)
{
    if (e > M_PI) {
        return e - 2.0 * M_PI;
    }
    if (e <= -M_PI) {
        return e + 2.0 * M_PI;
    }
    return e;
}

/* v = -gamma b1 a, omega = -b2 v - k alpha at the pose (x, y, theta), theta in (-pi, pi]. */
struct sordalen_c_command sordalen_c_point_step(const struct sordalen_c_frame *f, double gamma,
                                                double k, double x, double y, double theta)
{
    /* Eqs. (2)-(3). */
    double dx = x - f->x_r, dy = y - f->y_r;
    double x_e = f->cos_r * dx + f->sin_r * dy;
    double y_e = -f->sin_r * dx + f->cos_r * dy;
    double theta_e = wrap(theta - f->theta_r);
    /* Eqs. (5)-(7). */
    double beta = y_e / x_e;
    double phi = atan(beta);
    double theta_d = 2.0 * phi;
    double a = y_e == 0.0 ? x_e : (x_e * x_e + y_e * y_e) / y_e * phi;
    /* Eq. (8). */
    double alpha = wrap(theta_e - theta_d);
    /* Eqs. (12) (corrected) and (13). */
    double c = cos(theta_e), s = sin(theta_e);
    double b1 = c * (theta_d / beta - 1.0)
                + s * (theta_d / 2.0 * (1.0 - 1.0 / (beta * beta)) + 1.0 / beta);
    double den = (1.0 + beta * beta) * x_e;
    double b2 = c * 2.0 * beta / den - s * 2.0 / den;
    /* Eqs. (14)-(15). */
    struct sordalen_c_command u;
    u.v = -gamma * b1 * a;
    u.omega = -b2 * u.v - k * alpha;
    return u;
}
