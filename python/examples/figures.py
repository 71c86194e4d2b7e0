"""Figs. 4-6 of Sørdalen and Canudas de Wit (1993), drawn with matplotlib from `sordalen`.

    python python/examples/figures.py [--out out/python]

Fig. 4: the point law (gamma = 1.35, k = 4.60) from 16 poses on the unit circle, theta(0) =
pi/2, to the reference (0, 0, 0). Fig. 5: the corridor path of scenarios/corridor.toml and its
waypoints. Fig. 6: v(t) and omega(t) along the corridor. The same runs as `sordalen demo` draws
(continuous RK4 at 1 ms), written as fig4.png, fig5.png and fig6.png.
"""

import argparse
import math
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import sordalen as so  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[2]


def point_scenario(start):
    """A point-stabilisation scenario (one waypoint) with the gains of Fig. 4."""
    return {
        "gains": {"gamma": 1.35, "k": 4.60},
        "start": {"pose": list(start)},
        "waypoints": [{"pose": [0.0, 0.0, 0.0]}],
        "simulation": {"duration": 30.0, "mode": "continuous", "step": 1e-3},
    }


def fig4(out):
    fig, ax = plt.subplots(figsize=(6, 6))
    for j in range(16):
        phi = 2 * math.pi * j / 16
        run = so.simulate(point_scenario((math.cos(phi), math.sin(phi), math.pi / 2)))
        ax.plot(run.x, run.y, lw=1)
        ax.plot(run.x[0], run.y[0], "o", ms=3, color="k")
    ax.plot(0, 0, "k+", ms=12)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title("Fig. 4: the point law from 16 poses, θ(0) = π/2")
    fig.savefig(out / "fig4.png", dpi=120, bbox_inches="tight")
    plt.close(fig)


def fig5_and_6(out):
    corridor = ROOT / "scenarios" / "corridor.toml"
    run = so.simulate(corridor)
    # The waypoints, read back as the file gives them.
    try:
        import tomllib
    except ImportError:  # Python < 3.11
        import tomli as tomllib

    with open(corridor, "rb") as f:
        poses = [w["pose"] for w in tomllib.load(f)["waypoints"]]

    fig, ax = plt.subplots(figsize=(6, 6))
    ax.plot(run.x, run.y, lw=1.2, label="cart")
    for x, y, th in poses:
        ax.plot(x, y, "ks", ms=4)
        ax.arrow(x, y, 0.15 * math.cos(th), 0.15 * math.sin(th), head_width=0.04, color="k")
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title("Fig. 5: the corridor path and its waypoints")
    fig.savefig(out / "fig5.png", dpi=120, bbox_inches="tight")
    plt.close(fig)

    fig, (top, bottom) = plt.subplots(2, 1, figsize=(7, 5), sharex=True)
    top.plot(run.t, run.v, lw=1)
    bottom.plot(run.t, run.omega, lw=1)
    for t in run.switches["t"]:
        top.axvline(t, color="grey", lw=0.5, ls=":")
        bottom.axvline(t, color="grey", lw=0.5, ls=":")
    top.set_ylabel("v [m/s]")
    bottom.set_ylabel("ω [rad/s]")
    bottom.set_xlabel("t [s]")
    top.set_title("Fig. 6: v(t) and ω(t) along the corridor (switches dotted)")
    fig.savefig(out / "fig6.png", dpi=120, bbox_inches="tight")
    plt.close(fig)


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--out", default="out/python")
    out = pathlib.Path(p.parse_args().out)
    out.mkdir(parents=True, exist_ok=True)
    fig4(out)
    fig5_and_6(out)
    print(f"wrote fig4.png, fig5.png, fig6.png to {out}")


if __name__ == "__main__":
    main()
