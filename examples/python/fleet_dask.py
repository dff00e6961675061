"""Identify a fleet of motor logs in parallel with dask.distributed.

A folder of CSV logs (one per motor) is mapped over `algobs.identify` by a dask
`LocalCluster` (here 2 worker processes; point `Client` at a real cluster's scheduler to
spread the same code over many machines). Each task reads its file with algobs' reader and
returns the CLI's `identify --json` object; the results equal the serial run's exactly.

    pip install ./crates/algobs-py "dask[distributed]"
    python examples/python/fleet_dask.py --folder fleet --motors 8 --workers 2
"""

import argparse
import pathlib
import time

import algobs


def write_fleet(folder, motors=6, seconds=6.0):
    """Simulated logs of `motors` motors (A, B, Coulomb varying around the paper's), with
    reversals (sine input) and encoder noise, as CSV files; returns their paths."""
    folder = pathlib.Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    paths = []
    for i in range(motors):
        a, b, mu = 61.14 * (1 + 0.05 * i), 15.14 * (1 - 0.03 * i), 2.0 + 0.25 * i
        sim = algobs.simulate(a=a, b=b, mu=mu, duration=seconds, noise=1e-3, seed=i + 1,
                              sine_frequency=0.5, amplitude=3.0)
        path = folder / f"motor_{i:03d}.csv"
        with open(path, "w") as f:
            f.write("t,position,input\n")
            for row in zip(sim.t.tolist(), sim.measured.tolist(), sim.input.tolist()):
                f.write("%r,%r,%r\n" % row)
        paths.append(path)
    return paths


def identify_file(path):
    """One task: read a log and identify its motor (the CLI's `identify --json` object)."""
    log = algobs.read_log(path)
    return pathlib.Path(path).name, algobs.identify(log.t, log.position, log.input).to_dict()


def run_serial(paths):
    return dict(map(identify_file, paths))


def run_dask(paths, workers=2):
    from dask.distributed import Client, LocalCluster

    # Loopback only; one thread per worker process (the GIL is released inside identify, so
    # threads would do too).
    with LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, host="127.0.0.1",
                      dashboard_address=None) as cluster, Client(cluster) as client:
        futures = client.map(identify_file, [str(p) for p in paths])
        return dict(client.gather(futures))


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--folder", default="fleet", help="where the logs are written")
    p.add_argument("--motors", type=int, default=6)
    p.add_argument("--workers", type=int, default=2)
    args = p.parse_args(argv)
    paths = write_fleet(args.folder, args.motors)
    t0 = time.perf_counter()
    serial = run_serial(paths)
    t1 = time.perf_counter()
    parallel = run_dask(paths, args.workers)
    t2 = time.perf_counter()
    assert parallel == serial, "the dask run differs from the serial run"
    print(f"{'log':<16} {'A':>10} {'B':>10} {'coulomb':>10}")
    for name in sorted(serial):
        d = serial[name]
        print(f"{name:<16} {d['A']:>10.4f} {d['B']:>10.4f} {d['coulomb']:>10.4f}")
    print(f"serial {t1 - t0:.2f} s, dask with {args.workers} workers {t2 - t1:.2f} s "
          "(cluster start-up included); results equal")
    return serial, parallel


if __name__ == "__main__":
    main()
