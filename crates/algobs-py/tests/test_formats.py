"""The log formats beyond CSV, each written by its own library (tests/logwriters.py): ROS 2
MCAP, WPILib DataLog, Parquet give the CSV's numbers; position and input at different rates
are aligned; a SysIdRoutineLog routine gives SysId's gains; stream --udp sends the rows."""

import json
import math
import pathlib
import socket
import subprocess
import sys

import numpy as np
import pytest

from conftest import ROOT, read_cli_estimates, run_cli, write_csv
import logwriters as lw

A, B = 50.0, 7.5
N = 3001  # rows of the 1 kHz log


def need(module):
    return pytest.importorskip(module, reason=f"{module} (the format's own writer) is not installed")


@pytest.fixture(scope="module")
def base_log():
    t = np.arange(N) * 1e-3
    x = np.sin(2 * np.pi * 0.7 * t) + 0.3 * t
    u = np.cos(2 * np.pi * 1.3 * t)
    return t, x, u


def velocity(cli, tmp, path, *flags):
    out = tmp / (pathlib.Path(path).name + ".est.csv")
    run_cli(cli, "estimate", "--input", path, "--a", A, "--b", B, "--output", out, *flags)
    return read_cli_estimates(out)


def test_mcap_datalog_and_parquet_give_the_csv_velocity(cli, tmp_path, base_log):
    t, x, u = base_log
    want = velocity(cli, tmp_path, write_csv(tmp_path / "log.csv", t, x, u))
    ns = [k * 10**6 for k in range(N)]
    got = {}
    if need("mcap_ros2"):
        lw.write_mcap(tmp_path / "log.mcap", list(zip(ns, x)), list(zip(ns, u)))
        got["mcap"] = velocity(cli, tmp_path, tmp_path / "log.mcap", "--position-col",
                               "/joint_states.position[motor]", "--input-col", "/motor/voltage.data")
    if need("wpiutil"):
        # (A stamp of 0 is "now" to the writer: the log starts at 1 s.)
        lw.write_wpilog(tmp_path / "log.wpilog", [10**6 + 1000 * k for k in range(N)], x, u)
        got["wpilog"] = velocity(cli, tmp_path, tmp_path / "log.wpilog", "--position-col",
                                 "/motor/position", "--input-col", "/motor/voltage")
    if need("pyarrow"):
        lw.write_parquet(tmp_path / "log.parquet", t, x, u)
        got["parquet"] = velocity(cli, tmp_path, tmp_path / "log.parquet")
    for name, cols in got.items():
        assert len(cols["velocity"]) == N, name
        np.testing.assert_array_equal(np.isnan(cols["velocity"]), np.isnan(want["velocity"]), err_msg=name)
        np.testing.assert_allclose(cols["velocity"], want["velocity"], rtol=0, atol=1e-9, err_msg=name)
        np.testing.assert_allclose(cols["t"], t, rtol=0, atol=1e-12, err_msg=name)


def test_a_250_hz_input_held_to_1_khz_positions(cli, tmp_path):
    need("mcap_ros2")
    ns, theta, omega, inputs = lw.held_motor(A, B, 1000.0, 250.0, 3.0)
    assert len(ns) == N and len(inputs) == 751
    lw.write_mcap(tmp_path / "multi.mcap", list(zip(ns, theta)), inputs)
    cols = velocity(cli, tmp_path, tmp_path / "multi.mcap", "--position-col", "/joint_states.position[motor]",
                    "--input-col", "/motor/voltage.data", "--input-model", "hold", "--window", "0.1")
    assert len(cols["velocity"]) == N
    late = cols["t"] >= 0.2
    err = np.abs(cols["velocity"][late] - np.asarray(omega)[late])
    assert np.all(np.isfinite(err)) and err.max() <= 1e-4, err.max()


def test_a_missing_topic_or_entry_lists_what_the_log_holds(cli, tmp_path, base_log):
    t, x, u = base_log
    cases = []
    if need("mcap_ros2"):
        lw.write_mcap(tmp_path / "m.mcap", [(0, 1.0), (10**6, 2.0)], [(0, 0.5), (10**6, 0.5)])
        cases.append(("m.mcap", "/joint_states.position[leg]", ["/joint_states.position[arm]",
                                                                "/joint_states.position[motor]", "/motor/voltage.data"]))
    if need("wpiutil"):
        lw.write_wpilog(tmp_path / "w.wpilog", [10**6, 10**6 + 1000], [1.0, 2.0], [0.5, 0.5])
        cases.append(("w.wpilog", "/motor/pos", ["/motor/position", "/motor/voltage"]))
    for name, col, listed in cases:
        r = subprocess.run([str(cli), "estimate", "--input", tmp_path / name, "--a", "50", "--b", "7.5",
                            "--position-col", col, "--input-col", listed[-1]], capture_output=True)
        assert r.returncode != 0
        err = r.stderr.decode("utf-8")
        assert all(32 <= ord(c) < 127 or c == "\n" for c in err), err
        assert col in err and "--position-col" in err and all(n in err for n in listed), err


def test_identify_sysid_on_a_sysidroutinelog_routine(cli, tmp_path):
    need("wpilib")
    log = tmp_path / "arm.wpilog"
    w = subprocess.run([sys.executable, ROOT / "examples" / "python" / "sysid_routine.py", log],
                       capture_output=True, text=True)
    assert w.returncode == 0, w.stderr
    r = run_cli(cli, "identify", "--sysid", "--input", log, "--json")
    s = json.loads(r.stdout)["sysid"]
    turn = 2 * math.pi
    truth = {"kS": 0.25, "kV": 0.15 * turn, "kA": 0.02 * turn}
    # At least as close as least squares on Savitzky-Golay derivatives tuned on the truth.
    for key, tol in (("kS", 3e-3), ("kV", 6e-4), ("kA", 4e-3)):
        assert abs(s[key] / truth[key] - 1) <= tol, (key, s[key], truth[key])
    text = run_cli(cli, "identify", "--sysid", "--input", log).stdout
    assert "V s/turn" in text and "quasistatic-forward" in text


def test_stream_udp_sends_each_row_as_json(cli, tmp_path, base_log):
    t, x, u = base_log
    path = write_csv(tmp_path / "s.csv", t, x, u)
    sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    sock.bind(("127.0.0.1", 0))
    sock.settimeout(3.0)
    port = sock.getsockname()[1]
    out_path = tmp_path / "stdout.csv"
    with open(path) as stdin, open(out_path, "w") as stdout:
        p = subprocess.Popen([str(cli), "stream", "--a", "50", "--b", "7.5", "--window", "0.05", "--udp",
                              f"127.0.0.1:{port}"], stdin=stdin, stdout=stdout)
        got = []
        try:
            while len(got) < N:
                got.append(sock.recvfrom(65536)[0])
        except socket.timeout:
            pass
        assert p.wait(timeout=60) == 0
    sock.close()
    assert len(got) >= 0.99 * N and max(map(len, got)) <= 2048
    lines = out_path.read_text().splitlines()
    header, rows = lines[0].split(","), [r.split(",") for r in lines[1:]]
    by_t = {r[0]: r for r in rows}
    for d in got:
        obj = json.loads(d)
        text = d.decode()
        row = by_t[text.split(",")[0].split(": ")[1].rstrip("}")]
        for name, v in zip(header, row):
            key = "timestamp" if name == "t" else name
            if v == "":
                assert key not in obj
            else:
                # the same text as stdout
                assert f'"{key}": {v}' in text and obj[key] == float(v)


def test_read_log_reads_the_formats_with_their_alignment(tmp_path):
    need("mcap_ros2")
    import algobs

    lw.write_mcap(tmp_path / "r.mcap", [(k * 10**6, float(k)) for k in range(8)], [(0, 1.0), (4 * 10**6, 5.0)])
    cols = dict(position_col="/joint_states.position[motor]", input_col="/motor/voltage.data")
    held = algobs.read_log(tmp_path / "r.mcap", input_model="hold", **cols)
    np.testing.assert_array_equal(held.input, [1, 1, 1, 1, 5, 5, 5, 5])
    np.testing.assert_allclose(held.t, np.arange(8) * 1e-3, rtol=0, atol=1e-15)
    smooth = algobs.read_log(tmp_path / "r.mcap", **cols)
    np.testing.assert_array_equal(smooth.input, [1, 2, 3, 4, 5])
