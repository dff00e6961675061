"""algobs from Python in one page: simulate the paper's motor, estimate its velocity and
acceleration, compare with numpy.gradient and scipy's Savitzky-Golay filter, and plot each
estimate beside its error against the truth.

    pip install ./crates/algobs-py scipy      # matplotlib too for the figure
    python examples/python/quickstart.py [--plot quickstart.png]
"""

import argparse

import numpy as np

import algobs


# One colour per method (Okabe-Ito, as in algobs' own figures: the truth dashed black,
# the finite-memory observer green, differences vermillion).
TRUE, ALGOBS, GRAD, SAVGOL = "black", "#009e73", "#d55e00", "#56b4e9"


def _range(*ys, pad=0.08):
    """The range of the finite values of `ys`, padded."""
    v = np.concatenate([np.asarray(y)[np.isfinite(y)] for y in ys])
    lo, hi = float(v.min()), float(v.max())
    d = (hi - lo) * pad or 1.0
    return lo - d, hi + d


def figure_panels(t, sim, est, grad, sg, sg_acc, inside, rms):
    """The figure as data, row by row: velocity, acceleration and disturbance, each beside its
    error against the truth on the samples the RMS errors are taken on (`inside`). A method
    whose error is off a panel's scale says so in its legend, with its RMS error."""
    cut = lambda y: np.where(inside, y, np.nan)  # noqa: E731
    off = lambda e, unit: f" (numpy.gradient's: RMS {rms(e):.3g} {unit}, off scale)"  # noqa: E731
    ve = {"algobs": est.velocity - sim.omega, "grad": grad - sim.omega, "sg": sg - sim.omega}
    ae = {"algobs": est.acceleration - sim.alpha, "grad": np.gradient(grad, t) - sim.alpha,
          "sg": sg_acc - sim.alpha}
    de = est.disturbance - 2.0
    err = lambda name, e, color, unit: {  # noqa: E731
        "label": f"{name} (RMS {rms(e):.3g} {unit})", "y": cut(e), "color": color}
    return [
        {"title": "(a) Velocity", "ylabel": "velocity θ̇ (rad/s)",
         "ylim": _range(sim.omega, cut(grad)),
         "series": [
             {"label": "numpy.gradient", "y": grad, "color": GRAD, "lw": 0.5, "alpha": 0.5},
             {"label": "savgol_filter 101 (non-causal)", "y": sg, "color": SAVGOL},
             {"label": "algobs (causal)", "y": est.velocity, "color": ALGOBS},
             {"label": "true", "y": sim.omega, "color": TRUE, "style": "--"}]},
        {"title": "(b) Velocity error" + off(ve["grad"], "rad/s"), 
         "ylabel": "θ̇ₑ − θ̇ (rad/s)",
         "ylim": _range(cut(ve["algobs"]), cut(ve["sg"])),
         "series": [
             err("savgol_filter", ve["sg"], SAVGOL, "rad/s"),
             err("algobs", ve["algobs"], ALGOBS, "rad/s")]},
        {"title": "(c) Acceleration (numpy.gradient twice: off scale)",
         "ylabel": "acceleration θ̈ (rad/s²)",
         "ylim": _range(sim.alpha, cut(est.acceleration)),
         "series": [
             {"label": "savgol_filter 101 (non-causal)", "y": sg_acc, "color": SAVGOL},
             {"label": "algobs (causal)", "y": est.acceleration, "color": ALGOBS},
             {"label": "true", "y": sim.alpha, "color": TRUE, "style": "--"}]},
        {"title": "(d) Acceleration error" + off(ae["grad"], "rad/s²"), 
         "ylabel": "θ̈ₑ − θ̈ (rad/s²)",
         "ylim": _range(cut(ae["algobs"]), cut(ae["sg"])),
         "series": [
             err("savgol_filter", ae["sg"], SAVGOL, "rad/s²"),
             err("algobs", ae["algobs"], ALGOBS, "rad/s²")]},
        {"title": "(e) Disturbance Γ = μ sign θ̇ (no baseline estimates it)",
         "ylabel": "disturbance Γ (rad/s²)",
         "ylim": _range(cut(est.disturbance), [2.0]),
         "series": [
             {"label": "algobs", "y": est.disturbance, "color": ALGOBS},
             {"label": "true μ = 2", "y": np.full_like(t, 2.0), "color": TRUE, "style": "--"}]},
        {"title": "(f) Disturbance error", "ylabel": "Γₑ − Γ (rad/s²)",
         "ylim": _range(cut(de)),
         "series": [err("algobs", de, ALGOBS, "rad/s²")]},
    ]


def run(noise=1e-3):
    """Simulate, estimate and differentiate: the samples, each method's estimates, the samples
    the RMS errors are taken on (`inside`), and the rows of the printed table."""
    # Two seconds of the paper's motor at 1 kHz (A = 61.14, B = 15.14, mu = 2), noisy encoder.
    sim = algobs.simulate(duration=2.0, rate=1000.0, noise=noise, seed=1)
    t, y, u = sim.t, sim.measured, sim.input

    # The finite-memory observer (0.1 s window), as `algobs estimate --a 61.14 --b 15.14`.
    est = algobs.estimate(t, y, u, a=61.14, b=15.14, window=0.1)

    # Model-free baselines: central differences, and a 101-tap quadratic Savitzky-Golay filter.
    h = t[1] - t[0]
    grad = np.gradient(y, t)
    from scipy.signal import savgol_filter

    sg = savgol_filter(y, 101, 2, deriv=1, delta=h)
    sg_acc = savgol_filter(y, 101, 2, deriv=2, delta=h)

    inside = est.ready & (t <= t[-1] - 0.05)  # the filter's centred window needs 50 samples after

    def rms(x):
        return float(np.sqrt(np.mean(x[inside] ** 2)))

    rows = [
        ("algobs finite-memory (causal)", rms(est.velocity - sim.omega), rms(est.acceleration - sim.alpha)),
        ("numpy.gradient", rms(grad - sim.omega), rms(np.gradient(grad, t) - sim.alpha)),
        ("savgol_filter 101 taps (non-causal)", rms(sg - sim.omega), rms(sg_acc - sim.alpha)),
    ]
    return dict(t=t, sim=sim, est=est, grad=grad, sg=sg, sg_acc=sg_acc, inside=inside, rms=rms,
                rows=rows, noise=noise)


def figure_data(r):
    """The figure of `run`'s results as data: its title and its panels."""
    t, inside = r["t"], r["inside"]
    lo, hi = t[inside][0], t[inside][-1]
    title = (f"algobs quickstart: the paper's motor (A = 61.14, B = 15.14, μ = 2), "
             f"1 kHz, position noise σ = {r['noise']:g} rad\n"
             f"algobs: finite-memory observer, 0.1 s window; errors and their RMS on "
             f"[{lo:.2f}, {hi:.2f}] s, where algobs is ready and savgol's window inside the log")
    keys = ("sim", "est", "grad", "sg", "sg_acc", "inside", "rms")
    return title, figure_panels(t, *(r[k] for k in keys))


def draw(title, panels, t, path):
    """Draw the figure with matplotlib (False when it is not installed)."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return False
    fig, axes = plt.subplots(3, 2, sharex=True, figsize=(12, 9.5))
    for ax, p in zip(axes.flat, panels):
        for s in p["series"]:
            ax.plot(t, s["y"], s.get("style", "-"), lw=s.get("lw", 1.0), color=s["color"],
                    alpha=s.get("alpha", 1.0), label=s["label"])
        ax.set_title(p["title"], fontsize=10, loc="left")
        ax.set_ylabel(p["ylabel"])
        # Room above the data for the legend, one entry a line.
        lo, hi = p["ylim"]
        ax.set_ylim(lo, hi + 0.11 * (hi - lo) * len(p["series"]))
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8, loc="upper left", framealpha=0.9)
    for ax in axes[-1]:
        ax.set_xlabel("time t (s)")
    fig.suptitle(title, fontsize=11)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    return True


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--plot", default="quickstart.png", help="figure file (needs matplotlib); '' for none")
    p.add_argument("--noise", type=float, default=1e-3, help="position noise (rad)")
    args = p.parse_args(argv)

    r = run(args.noise)
    rows, est, rms, inside = r["rows"], r["est"], r["rms"], r["inside"]
    print(f"{'method':<38} {'velocity RMS':>14} {'accel. RMS':>12}")
    for name, ve, ae in rows:
        print(f"{name:<38} {ve:>14.3e} {ae:>12.3e}")
    # The disturbance Gamma: here the Coulomb friction mu sign(theta') = 2 rad/s^2.
    print(f"algobs disturbance: mean {np.mean(est.disturbance[inside]):.3f}, RMS error "
          f"{rms(est.disturbance - 2.0):.3f} rad/s^2 (true: 2.0; no baseline estimates it)")

    if args.plot:
        title, panels = figure_data(r)
        if draw(title, panels, r["t"], args.plot):
            print(f"figure: {args.plot}")
        else:
            print("matplotlib is not installed: no figure")
    return rows


if __name__ == "__main__":
    main()
