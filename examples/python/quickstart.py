"""algobs from Python in one page: simulate the paper's motor, estimate its velocity and
acceleration, compare with numpy.gradient and scipy's Savitzky-Golay filter, and plot.

    pip install ./crates/algobs-py scipy      # matplotlib too for the figure
    python examples/python/quickstart.py [--plot quickstart.png]
"""

import argparse

import numpy as np

import algobs


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--plot", default="quickstart.png", help="figure file (needs matplotlib); '' for none")
    p.add_argument("--noise", type=float, default=1e-3, help="position noise (rad)")
    args = p.parse_args(argv)

    # Two seconds of the paper's motor at 1 kHz (A = 61.14, B = 15.14, mu = 2), noisy encoder.
    sim = algobs.simulate(duration=2.0, rate=1000.0, noise=args.noise, seed=1)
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
    print(f"{'method':<38} {'velocity RMS':>14} {'accel. RMS':>12}")
    for name, ve, ae in rows:
        print(f"{name:<38} {ve:>14.3e} {ae:>12.3e}")
    # The disturbance Gamma: here the Coulomb friction mu sign(theta') = 2 rad/s^2.
    print(f"algobs disturbance: mean {np.mean(est.disturbance[inside]):.3f}, RMS error "
          f"{rms(est.disturbance - 2.0):.3f} rad/s^2 (true: 2.0; no baseline estimates it)")

    if args.plot:
        try:
            import matplotlib

            matplotlib.use("Agg")
            import matplotlib.pyplot as plt
        except ImportError:
            print("matplotlib is not installed: no figure")
            return rows
        fig, ax = plt.subplots(2, 1, sharex=True, figsize=(8, 6))
        ax[0].plot(t, grad, lw=0.5, color="0.7", label="numpy.gradient")
        ax[0].plot(t, sg, lw=1, label="savgol_filter (101)")
        ax[0].plot(t, est.velocity, lw=1, label="algobs")
        ax[0].plot(t, sim.omega, "k--", lw=1, label="true")
        ax[0].set_ylabel("velocity (rad/s)")
        ax[0].legend()
        ax[1].plot(t, sg_acc, lw=1, label="savgol_filter (101)")
        ax[1].plot(t, est.acceleration, lw=1, label="algobs")
        ax[1].plot(t, sim.alpha, "k--", lw=1, label="true")
        ax[1].set_ylabel("acceleration (rad/s^2)")
        ax[1].set_xlabel("t (s)")
        ax[1].set_ylim(-40, 60)
        fig.tight_layout()
        fig.savefig(args.plot, dpi=120)
        print(f"figure: {args.plot}")
    return rows


if __name__ == "__main__":
    main()
