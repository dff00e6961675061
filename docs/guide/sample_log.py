"""Write the guide's sample log: the paper's motor (A = 61.14, B = 15.14, Coulomb mu = 2) driven
by V = 3 sin(2 pi 0.5 t), so it reverses every second, 10 s at 1 kHz, Gaussian position noise
of 1e-3 rad (seed 1); columns t,position,input, the default names of `algobs estimate`,
`identify` and `stream`.

    python3 docs/guide/sample_log.py [FILE]      (default out/sample.csv; needs the Python
                                                  package: pip install ./crates/algobs-py)
"""

import os
import sys

import algobs


def main(path="out/sample.csv"):
    sim = algobs.simulate(duration=10.0, rate=1000.0, noise=1e-3, seed=1, sine_frequency=0.5, amplitude=3.0)
    os.makedirs(os.path.dirname(path) or ".", exist_ok=True)
    with open(path, "w") as f:
        f.write("t,position,input\n")
        # repr: the shortest text that reads back as the same double.
        f.writelines(f"{t!r},{y!r},{u!r}\n" for t, y, u in zip(sim.t.tolist(), sim.measured.tolist(), sim.input.tolist()))
    print(f"{path}: {len(sim)} rows, t from 0 to {sim.t[-1]:g} s")


if __name__ == "__main__":
    main(*sys.argv[1:2])
