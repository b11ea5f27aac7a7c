"""The core from Python: parity with the command line to the last bit, the
same sentences for bad values, the renderer's frame, your controller in the
loop against the same commands replayed as an [operator] track."""

import io
import json
import math
import struct
import zlib

import numpy as np
import pytest

import slewsway


def csv_columns(text):
    lines = text.strip().splitlines()
    header = lines[0].split(",")
    rows = [line.split(",") for line in lines[1:]]
    return {
        name: np.array([float(r[i]) if r[i] != "" else math.nan for r in rows])
        for i, name in enumerate(header)
    }


def assert_same_bits(python, cli):
    assert list(python) == list(cli)
    for name in cli:
        a, b = np.asarray(python[name]), cli[name]
        assert a.shape == b.shape, name
        # Bit for bit: the same float64 (NaN where a cell is empty).
        assert np.array_equal(a.view(np.uint64), b.view(np.uint64)) or (
            np.array_equal(np.isnan(a), np.isnan(b))
            and np.array_equal(a[~np.isnan(a)].view(np.uint64), b[~np.isnan(b)].view(np.uint64))
        ), name


@pytest.mark.parametrize("preset", slewsway.presets())
def test_simulate_equals_the_command_line_for_every_preset(cli, preset):
    args = ["--preset", preset, "--duration", 12, "--dt", 0.05]
    out = cli("simulate", *args).stdout
    python = slewsway.simulate(preset, duration=12, dt=0.05)
    assert_same_bits(python, csv_columns(out))
    assert list(python) == slewsway.CSV_COLUMNS


def test_keywords_override_as_flags_do(cli):
    out = cli("simulate", "--preset", "stop-at-180", "--length", 0.6, "--mass", 2,
              "--shaper", "zvd", "--duration", 20, "--dt", 0.02).stdout
    python = slewsway.simulate("stop-at-180", length=0.6, mass=2, shaper="zvd", duration=20, dt=0.02)
    assert_same_bits(python, csv_columns(out))
    linear = slewsway.simulate(model="linear", duration=5)
    assert_same_bits(linear, csv_columns(cli("simulate", "--model", "linear", "--duration", 5).stdout))


def test_info_shaping_and_sweep_are_the_commands(cli):
    got = slewsway.info("shaped-stop")
    want = json.loads(cli("info", "--preset", "shaped-stop", "--json").stdout)
    assert got == want
    # The task's numbers are keywords too (task_sway = --task-sway).
    got = slewsway.info("task-paper", task_sway=0.02, task_hold=1.5)
    want = json.loads(cli("info", "--preset", "task-paper", "--task-sway", 0.02,
                          "--task-hold", 1.5, "--json").stdout)
    assert got == want and got["task_done"]
    assert got != slewsway.info("task-paper")
    sh = slewsway.shaping("shaped-stop", shapers="zv,zvd", points=5)
    want = cli("shaping", "--preset", "shaped-stop", "--shapers", "zv,zvd", "--points", 5).stdout
    header = want.splitlines()[0].split(",")
    assert list(sh) == header
    rows = [l.split(",") for l in want.strip().splitlines()[1:]]
    for i, name in enumerate(header):
        column = [r[i] for r in rows]
        if isinstance(sh[name], list):
            assert sh[name] == column
        else:
            assert np.array_equal(sh[name], np.array([float(c) if c else math.nan for c in column]),
                                  equal_nan=True), name
    along = slewsway.shaping("heavy-hook", axis="hook-mass", shapers="zvd", points=3)
    want = csv_columns(cli("shaping", "--preset", "heavy-hook", "--axis", "hook-mass",
                           "--shapers", "zvd", "--points", 3).stdout.replace("zvd", "0"))
    assert np.array_equal(along["hook_mass"], want["hook_mass"])
    assert np.array_equal(along["residual_sway"], want["residual_sway"])
    sw = slewsway.sweep(omega_from=0.1, omega_to=2, points=6, duration=20)
    want = cli("sweep", "--omega-from", 0.1, "--omega-to", 2, "--points", 6, "--duration", 20).stdout
    assert_same_bits(sw, csv_columns(want))


def bad_value(row):
    """A value outside the row's range."""
    hi, lo = row["max"], row["min"]
    return hi + 1.0 + abs(hi) if math.isfinite(hi) else lo - 1.0 - abs(lo)


@pytest.mark.parametrize("key", list(slewsway.parameters()))
def test_every_bad_value_raises_the_sentence_the_cli_prints(cli, key):
    row = slewsway.parameters()[key]
    v = bad_value(row)
    r = cli("info", row["flag"], repr(v), check=False)
    assert r.returncode == 2, r.stdout
    sentence = r.stderr.strip().removeprefix("error: ")
    with pytest.raises(ValueError) as e:
        slewsway.info(**{key: v})
    assert str(e.value) == sentence


def test_unknown_keywords_and_wrong_types_raise_type_error():
    with pytest.raises(TypeError, match="'lenght'"):
        slewsway.simulate(lenght=1.0)
    with pytest.raises(TypeError, match="length must be a number"):
        slewsway.simulate(length="long")
    with pytest.raises(ValueError, match="unknown shaper 'zz'"):
        slewsway.simulate(shaper="zz")
    with pytest.raises(ValueError, match="preset"):
        slewsway.simulate("no-such-preset")


def read_png(data):
    """RGB(A) 8-bit PNG → (H, W, 3) uint8 (a test's own decoder)."""
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    pos, idat, width = 8, b"", None
    while pos < len(data):
        (length,) = struct.unpack(">I", data[pos:pos + 4])
        kind, body = data[pos + 4:pos + 8], data[pos + 8:pos + 8 + length]
        pos += 12 + length
        if kind == b"IHDR":
            width, height, depth, color = struct.unpack(">IIBB", body[:10])
            assert depth == 8 and color in (2, 6)
            channels = 3 if color == 2 else 4
        elif kind == b"IDAT":
            idat += body
    raw = zlib.decompress(idat)
    stride = width * channels
    out = np.zeros((height, stride), np.uint8)
    prev = np.zeros(stride, np.int32)
    for y in range(height):
        f = raw[y * (stride + 1)]
        line = np.frombuffer(raw, np.uint8, stride, y * (stride + 1) + 1).astype(np.int32)
        cur = np.zeros(stride, np.int32)
        for x in range(stride):
            a = cur[x - channels] if x >= channels else 0
            b = prev[x]
            c = prev[x - channels] if x >= channels else 0
            if f == 0:
                p = 0
            elif f == 1:
                p = a
            elif f == 2:
                p = b
            elif f == 3:
                p = (a + b) // 2
            else:
                pa, pb, pc = abs(b - c), abs(a - c), abs(a + b - 2 * c)
                p = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
            cur[x] = (line[x] + p) & 0xFF
        out[y] = cur
        prev = cur
    return out.reshape(height, width, channels)[:, :, :3]


def test_a_rendered_frame_is_the_png_the_cli_writes(cli, tmp_path):
    png = tmp_path / "frame.png"
    cli("render", "--preset", "stop-at-180", "--time", 12, "--view", "top", "--width", 96,
        "--height", 64, "--deterministic", "--out", png)
    frame = slewsway.render("stop-at-180", time=12, view="top", width=96, height=64,
                            deterministic=True)
    assert frame.shape == (64, 96, 3) and frame.dtype == np.uint8
    assert np.array_equal(frame, read_png(png.read_bytes()))
    # Not a blank picture: the crane and the sky differ.
    assert frame.std() > 10
    # A scenario's [display] table is what a keyword left out takes, as on
    # the command line.
    shown = tmp_path / "shown.toml"
    shown.write_text('[display]\nview = "top"\nexaggerate = 5\n')
    cli("render", "--scenario", shown, "--time", 12, "--width", 96, "--height", 64,
        "--deterministic", "--out", png)
    from_file = slewsway.render(scenario=str(shown), time=12, width=96, height=64,
                                deterministic=True)
    assert np.array_equal(from_file, read_png(png.read_bytes()))
    given = slewsway.render(scenario=str(shown), time=12, view="inertial", exaggerate=1,
                            width=96, height=64, deterministic=True)
    assert not np.array_equal(from_file, given)


def test_a_python_controller_is_its_commands_replayed_as_an_operator_track(cli, tmp_path):
    given = []

    def controller(t, m):
        x = m["offset"][0]
        d = {"slew": max(-1.0, min(1.0, 0.8 * math.sin(0.2 * t) - 0.3 * x)),
             "trolley": -0.6 * math.cos(0.15 * t)}
        if t < 8:
            d["hoist"] = 0.5
        given.append((t, d.get("slew", 0.0), d.get("trolley", 0.0), d.get("hoist", 0.0)))
        return d

    run = slewsway.simulate("task-tower", controller=controller, control_period=0.1,
                            duration=30, dt=0.05)
    assert len(given) == 301  # t = 0, 0.1, …, 30
    track = ", ".join(
        f"{{ t = {t!r}, slew = {s!r}, trolley = {tr!r}, hoist = {h!r} }}" for t, s, tr, h in given
    )
    scenario = tmp_path / "replay.toml"
    preset = cli("info", "--preset", "task-tower").stdout  # the preset exists
    assert preset
    from pathlib import Path
    base = (Path(__file__).resolve().parents[2] / "assets" / "task-tower.toml").read_text()
    base = base.split("[task]")[0]
    scenario.write_text(base + f"\n[operator]\ncommands = [ {track} ]\n")
    out = cli("simulate", "--scenario", scenario, "--duration", 30, "--dt", 0.05).stdout
    assert_same_bits(run, csv_columns(out))
    # The controller moved the crane.
    assert np.ptp(run["phi"]) > 0.05 and np.ptp(run["length"]) > 1.0


def test_a_controller_error_stops_the_run_with_its_own_exception():
    def broken(t, m):
        if t > 1:
            raise KeyError("mine")
        return {"slew": 0.1}

    with pytest.raises(KeyError, match="mine"):
        slewsway.simulate("task-tower", controller=broken, duration=5)
    with pytest.raises(TypeError, match="must return a dict"):
        slewsway.simulate("task-tower", controller=lambda t, m: 0.5, duration=1)
    with pytest.raises(ValueError, match="axes are slew, trolley and hoist"):
        slewsway.simulate("task-tower", controller=lambda t, m: {"boom": 1.0}, duration=1)


def test_a_controller_drives_a_crane_without_trolley_or_hoist():
    run = slewsway.simulate("paper", controller=lambda t, m: {"slew": 0.5, "hoist": 1.0},
                            control_period=0.1, duration=10, sensor_noise=0.001)
    # The slew at half its ω after the operator's 0.1 rad/s² ramp; no hoist to move.
    assert run["slew_rate"][-1] == pytest.approx(0.5 * slewsway.info()["omega"])
    assert np.all(run["length"] == run["length"][0])


def test_a_python_controller_corrects_a_plan_through_the_controller_interface():
    """controller_mode="correction": the callable damps the sway of
    feedback-stop's planned slew as the built-in PD does, on top of the plan."""
    g = 9.81
    gp = 2 * 0.5 * math.sqrt(g / 30.0)  # the PD's default gain, ζ_c = 0.5

    def pd(t, m):
        # The tip toward the payload's offset (the PD of physics::control
        # without its return-to-plan term), as rate deflections.
        x, y = m["offset"]
        ex, ey = m["equilibrium"]
        r = m["trolley"]["value"]
        return {"slew": -gp * (x - ex) / (r * m["slew"]["max_rate"]),
                "trolley": gp * (y - ey) / m["trolley"]["max_rate"]}

    open_loop = slewsway.simulate("feedback-stop", controller="none", duration=60, dt=0.05)
    mine = slewsway.simulate("feedback-stop", controller=pd, controller_mode="correction",
                             duration=60, dt=0.05)
    late = open_loop["t"] > 40
    sway = lambda r: np.hypot(r["x1"], r["y1"])[late].max()
    assert sway(mine) < 0.5 * sway(open_loop), (sway(mine), sway(open_loop))
    # The plan still stops the boom at 90° (the correction adds to it).
    assert abs(math.degrees(mine["phi"][-1]) - 90.0) < 5.0

    def broken(t, m):
        raise RuntimeError("mine")

    with pytest.raises(RuntimeError, match="mine"):
        slewsway.simulate("feedback-stop", controller=broken, controller_mode="correction", duration=2)
    with pytest.raises(ValueError, match="controller_mode"):
        slewsway.simulate(controller=pd, controller_mode="both")
