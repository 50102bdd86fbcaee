"""The Python package against the command line: the same conversions, the same simulation,
the same pixels, the same errors; animations that decode. ROTVIZ_BIN names the `rotviz`
binary to compare with (.ci/run sets it)."""

import base64
import json
import os
import re
import struct
import subprocess
import sys
import zlib
from pathlib import Path

import numpy as np
import html
import pytest

import rotviz

ROOT = Path(__file__).resolve().parents[2]
BIN = os.environ.get("ROTVIZ_BIN", str(ROOT / "target" / "debug" / "rotviz"))


def cli(*args: str) -> bytes:
    assert Path(BIN).is_file(), f"no rotviz binary at {BIN}; build it or set ROTVIZ_BIN"
    return subprocess.run([BIN, *args], check=True, capture_output=True).stdout


def decode_png(data: bytes) -> np.ndarray:
    """An 8-bit RGBA PNG's pixels, by the book (no image library in the test)."""
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    at, idat, width, height = 8, b"", 0, 0
    while at < len(data):
        (length,) = struct.unpack(">I", data[at : at + 4])
        kind, body = data[at + 4 : at + 8], data[at + 8 : at + 8 + length]
        if kind == b"IHDR":
            width, height, depth, colour = struct.unpack(">IIBB", body[:10])
            assert (depth, colour) == (8, 6), "RGBA8"
        elif kind == b"IDAT":
            idat += body
        at += 12 + length
    raw = zlib.decompress(idat)
    stride, bpp = width * 4, 4
    out = np.zeros((height, stride), dtype=np.uint8)
    prev = np.zeros(stride, dtype=np.int32)
    for y in range(height):
        f = raw[y * (stride + 1)]
        line = np.frombuffer(raw[y * (stride + 1) + 1 : (y + 1) * (stride + 1)], dtype=np.uint8).astype(np.int32)
        cur = np.zeros(stride, dtype=np.int32)
        for x in range(stride):
            a = cur[x - bpp] if x >= bpp else 0
            b = prev[x]
            c = prev[x - bpp] if x >= bpp else 0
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
    return out.reshape(height, width, 4)


def test_convert_agrees_with_the_command_line():
    ours = rotviz.convert(euler=(60, 40, 75), degrees=True)
    theirs = json.loads(cli("convert", "--euler", "60", "40", "75", "--degrees", "--json"))
    assert set(ours) == set(theirs)
    assert isinstance(ours["matrix"], np.ndarray) and ours["matrix"].shape == (3, 3)
    assert np.array_equal(ours["matrix"], np.array(theirs["matrix"]))
    assert ours["angle"] == theirs["angle"]
    assert ours["cayley_klein"]["alpha"] == complex(*theirs["cayley_klein"]["alpha"])
    # Other inputs and conventions, and a matrix round trip.
    back = rotviz.convert(matrix=ours["matrix"])
    assert np.allclose(back["matrix"], ours["matrix"], atol=1e-15)
    zyx = rotviz.convert(quaternion=(1, 0, 0, 0), convention="zyx-active")
    assert np.array_equal(zyx["matrix"], np.eye(3))
    with pytest.raises(ValueError):
        rotviz.convert(euler=(1, 2))
    with pytest.raises(ValueError):
        rotviz.convert(euler=(1, 2, 3), convention="abc")


def test_simulate_matches_the_csv():
    ours = rotviz.Scene.preset("ex14-symmetric-box").simulate()
    csv = cli("simulate", "--preset", "ex14-symmetric-box").decode()
    header, *rows = csv.strip().split("\n")
    names = header.split(",")
    table = np.array([[float(v) for v in r.split(",")] for r in rows])
    for i, name in enumerate(names):
        assert np.array_equal(ours[name], table[:, i]), name
    assert ours["A"].shape == (len(rows), 3, 3)
    assert np.array_equal(ours["A"][7], table[7, names.index("a11") :].reshape(3, 3))
    assert np.array_equal(ours["omega"][:, 2], table[:, names.index("omega_z")])
    assert ours["t"][-1] == 10.0


def test_inertia_matches_the_command_line(tmp_path):
    ours = rotviz.Scene.preset("dzhanibekov").inertia()
    theirs = json.loads(cli("inertia", "--preset", "dzhanibekov", "--json"))
    assert set(ours) == set(theirs)
    for key, value in theirs.items():
        if isinstance(value, str):
            assert ours[key] == value
        else:
            assert np.array_equal(ours[key], np.array(value)), key
    assert ours["inertia_at_fixed_point"].shape == (3, 3)
    # A mesh beside a scene file is read; the same scene as text is refused (no folder).
    bracket = str(ROOT / "examples" / "l-bracket" / "l-bracket.toml")
    assert rotviz.Scene.from_file(bracket).inertia()["mass"] > 0
    with pytest.raises(rotviz.SceneError, match="reads no files"):
        rotviz.Scene.from_toml(open(bracket).read())


def test_render_is_the_still_of_the_command_line(tmp_path):
    scene = rotviz.Scene.preset("euler-sweep")
    pixels = scene.render(2.5, 320, 180)
    assert pixels.shape == (180, 320, 4) and pixels.dtype == np.uint8
    path = tmp_path / "cli.png"
    cli("render", "--preset", "euler-sweep", "--still", "2.5", "--size", "320x180", "--quiet", "--out", str(path))
    theirs = path.read_bytes()
    ours = tmp_path / "ours.png"
    scene.still(2.5, str(ours), 320, 180)
    assert ours.read_bytes() == theirs, "the same PNG, byte for byte"
    assert np.array_equal(decode_png(theirs), pixels), "the array is the PNG's pixels"
    # Frames: the scene's own times, or n spanning the duration.
    frames = list(scene.frames(3, 64, 36))
    assert len(frames) == 3 and not np.array_equal(frames[0], frames[2])
    with pytest.raises(ValueError):
        scene.render(99.0)
    with pytest.raises(ValueError):
        scene.still(1.0, str(tmp_path / "fig.tiff"))


def test_scene_errors_carry_line_and_column():
    text = "[body]\nhalf_extents = [1, 1, 1, 4]\nmass = 1\n[motion]\ntype = \"torque_free\"\nduration = 1\n"
    with pytest.raises(rotviz.SceneError) as info:
        rotviz.Scene.from_toml(text, "bad.toml")
    e = info.value
    assert (e.line, e.column) == (2, 16)
    assert "expected an array of 3 numbers, got 4" in str(e)
    assert str(e).startswith("bad.toml:2:16:")
    # The same message as the command line's.
    bad = Path(os.environ.get("TMPDIR", "/tmp")) / f"rotviz-py-bad-{os.getpid()}.toml"
    bad.write_text(text)
    try:
        out = subprocess.run([BIN, "simulate", str(bad)], capture_output=True, text=True)
        assert out.returncode == 2
        with pytest.raises(rotviz.SceneError) as again:
            rotviz.Scene.from_file(str(bad))
        assert out.stderr.strip() == f"rotviz: {again.value}"
    finally:
        bad.unlink()
    with pytest.raises(rotviz.SceneError):
        rotviz.Scene.preset("no-such-preset")
    with pytest.raises(rotviz.SceneError):
        rotviz.Scene(body={"half_extents": [1, 1, 1], "mass": -1}, motion={"type": "torque_free", "duration": 1})


def test_degrees_in_a_radians_key_warn_as_on_the_command_line(tmp_path):
    text = "[body]\nhalf_extents = [1, 0.6, 0.3]\nmass = 1\n[motion]\ntype = \"torque_free\"\neuler = [0, 30, 0]\nomega = [0, 0, 1]\nduration = 1\n"
    with pytest.warns(rotviz.SceneWarning, match=r"odd.toml:6:9: `euler` is in radians.*`euler_deg`"):
        scene = rotviz.Scene.from_toml(text, "odd.toml")
    assert len(scene.warnings) == 1
    # The command line says the same, and draws the scene as written.
    odd = tmp_path / "odd.toml"
    odd.write_text(text)
    out = subprocess.run([BIN, "simulate", str(odd)], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert f"warning: {odd}:6:9: `euler` is in radians" in out.stderr
    # Radians that read as radians say nothing.
    assert rotviz.Scene.from_toml(text.replace("[0, 30, 0]", "[0, 0.5, 0]")).warnings == []


def test_keyword_scenes_mirror_the_tables():
    scene = rotviz.Scene(
        body={"half_extents": [1.0, 1.0, 0.5], "mass": 3.0},
        motion={"type": "torque_free", "euler": [0.0, 0.3, 0.0], "omega": [0.6, -0.2, 2.0], "duration": 10.0},
        output={"fps": 30.0, "size": [1280, 720]},
        name="ex14-symmetric-box",
    )
    preset = rotviz.Scene.preset("ex14-symmetric-box")
    assert scene.name == "ex14-symmetric-box"
    a, b = scene.simulate(), preset.simulate()
    assert np.array_equal(a["A"], b["A"])


def _html_payload(html: str) -> tuple:
    m = re.search(r'src="data:([^;]+);base64,([^"]+)"', html)
    assert m, html[:200]
    return m.group(1), base64.b64decode(m.group(2))


def test_inline_animations_hold_decodable_files(tmp_path):
    scene = rotviz.Scene.preset("euler-sweep")
    apng = scene.animate("apng", 96, 54, frames=6)
    kind, data = _html_payload(apng._repr_html_())
    assert kind == "image/apng" and apng._repr_html_().startswith("<img")
    actl = data.index(b"acTL")
    (num_frames, plays) = struct.unpack(">II", data[actl + 4 : actl + 12])
    assert (num_frames, plays) == (6, 0)
    # The first frame is the still at t = 0.
    first = decode_png(data)
    assert np.array_equal(first, scene.render(0.0, 96, 54))
    gif = scene.animate("gif", 96, 54, frames=4)
    kind, data = _html_payload(gif._repr_html_())
    assert kind == "image/gif" and data[:6] == b"GIF89a"
    mp4 = scene.animate("mp4", 96, 54, frames=4)
    html = mp4._repr_html_()
    assert html.startswith("<video")
    kind, data = _html_payload(html)
    assert kind == "video/mp4" and data[4:8] == b"ftyp"
    assert data.index(b"moov") < data.index(b"mdat"), "fast start"
    mp4.save(str(tmp_path / "sweep.mp4"))
    assert (tmp_path / "sweep.mp4").read_bytes() == mp4.data
    # The same bytes as the command line writes.
    path = tmp_path / "cli.gif"
    cli("render", "--preset", "euler-sweep", "--frames", "4", "--size", "96x54", "--quiet", "--out", str(path))
    assert path.read_bytes() == gif.data
    with pytest.raises(ValueError):
        scene.animate("png")


def test_the_lecture_example_runs(tmp_path):
    import matplotlib  # noqa: F401  (the example plots with it; .ci/run installs it)

    out = subprocess.run(
        [sys.executable, str(ROOT / "examples" / "lecture.py"), str(tmp_path)],
        capture_output=True,
        text=True,
    )
    assert out.returncode == 0, out.stderr
    html = (tmp_path / "sweep.html").read_text()
    kind, data = _html_payload(html)
    assert kind == "video/mp4" and data[4:8] == b"ftyp"
    assert (tmp_path / "omega.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    box = (tmp_path / "box.png").read_bytes()
    assert struct.unpack(">II", box[16:24]) == (640, 360)


def test_rendering_releases_the_gil():
    import threading
    import time

    scene = rotviz.Scene.preset("tennis-racket")
    ticks = ticks_while(lambda: scene.animate("apng", 320, 180, frames=40))
    assert ticks > 20, f"the main thread ran {ticks} times while rendering"


def ticks_while(work) -> int:
    """How often this thread ran Python code (every millisecond at most) while ``work`` ran on
    another: many times if ``work`` released the GIL."""
    import threading
    import time

    done = threading.Event()
    ticks = 0

    def run():
        work()
        done.set()

    worker = threading.Thread(target=run)
    worker.start()
    while not done.is_set():
        ticks += 1
        time.sleep(0.001)
    worker.join()
    return ticks


def test_vector_stills_are_the_command_lines(tmp_path):
    scene = rotviz.Scene.preset("euler-sweep")
    for kind in ("svg", "pdf"):
        theirs = tmp_path / f"cli.{kind}"
        cli("render", "--preset", "euler-sweep", "--still", "3", "--size", "640x360", "--quiet", "--out", str(theirs))
        ours = tmp_path / f"ours.{kind}"
        scene.still(3.0, str(ours), 640, 360)
        assert ours.read_bytes() == theirs.read_bytes(), kind
    assert (tmp_path / "ours.pdf").read_bytes().startswith(b"%PDF-")
    svg = scene.svg(3.0, 640, 360)
    assert isinstance(svg, str) and svg._repr_svg_().startswith("<?xml")
    assert "<text" in svg and "θ" in svg
    outlined = tmp_path / "outlined.svg"
    scene.still(3.0, str(outlined), 640, 360, text_as_paths=True)
    assert "<text" not in outlined.read_text()
    with pytest.raises(ValueError):
        scene.still(3.0, str(tmp_path / "x.gif"))
    with pytest.raises(ValueError):
        scene.still(3.0, str(tmp_path / "x.png"), text_as_paths=True)


def test_latex_animations_and_steps_are_the_command_lines(tmp_path):
    scene = rotviz.Scene.preset("euler-sweep")
    for name, flags, keywords in [
        ("sweep", ["--frames", "12", "--poster", "1", "--controls", "--width", "8cm"],
         dict(frames=12, poster=1.0, controls=True, print_width="8cm")),
        ("steps", ["--steps", "0,1.5,3"], dict(steps=[0, 1.5, 3])),
    ]:
        (tmp_path / "cli").mkdir(exist_ok=True)
        (tmp_path / "py").mkdir(exist_ok=True)
        cli("render", "--preset", "euler-sweep", "--size", "640x360", *flags, "--quiet",
            "--out", str(tmp_path / "cli" / f"{name}.tex"))
        scene.latex(str(tmp_path / "py" / f"{name}.tex"), width=640, height=360, **keywords)
        for suffix in ["-frames.pdf", ".timeline"]:
            theirs = tmp_path / "cli" / f"{name}{suffix}"
            ours = tmp_path / "py" / f"{name}{suffix}"
            assert ours.exists() == theirs.exists(), suffix
            if theirs.exists():
                assert ours.read_bytes() == theirs.read_bytes(), name + suffix
        snippet = (tmp_path / "py" / f"{name}.tex").read_text()
        assert snippet == (tmp_path / "cli" / f"{name}.tex").read_text().replace("/cli/", "/py/")
    assert "\\animategraphics[poster=3,controls,loop" in (tmp_path / "py" / "sweep.tex").read_text()
    with pytest.raises(ValueError, match="poster 99"):
        scene.latex(str(tmp_path / "x.tex"), poster=99)
    with pytest.raises(ValueError, match="loops 3"):
        scene.latex(str(tmp_path / "x.tex"), loops=3)
    assert not (tmp_path / "x.tex").exists()


def test_cropped_and_sized_stills_are_the_command_lines(tmp_path):
    """``crop`` and ``print_width`` are ``--crop`` and ``--width``: the same bytes, with the
    scene's labels in points."""
    source = (ROOT / "examples" / "omega-components.toml").read_text() + "label_size_pt = 9.0\n"
    path = tmp_path / "print.toml"
    path.write_text(source)
    scene = rotviz.Scene.from_toml(source)
    for kind in ("png", "svg", "pdf"):
        theirs = tmp_path / f"cli.{kind}"
        cli("render", str(path), "--still", "2.9", "--crop", "20", "--width", "8cm", "--quiet", "--out", str(theirs))
        ours = tmp_path / f"ours.{kind}"
        scene.still(2.9, str(ours), crop=20, print_width="8cm")
        assert ours.read_bytes() == theirs.read_bytes(), kind
    assert 'width="226.772pt"' in (tmp_path / "ours.svg").read_text()
    with pytest.raises(ValueError, match="mm, cm, in or pt"):
        scene.still(2.9, str(tmp_path / "x.pdf"), print_width="8")


def test_interactive_page_is_the_clis_page_and_shows_inline(tmp_path):
    scene = rotviz.Scene.preset("euler-sweep")
    page = scene.interactive(t=2.0)
    written = tmp_path / "cli.html"
    cli("render", "--preset", "euler-sweep", "--still", "2", "--quiet", "--out", str(written))
    # The same bytes as the command line's page.
    assert page.page == written.read_text(encoding="utf-8")
    saved = tmp_path / "saved.html"
    page.save(str(saved))
    assert saved.read_bytes() == written.read_bytes()
    # Inline: the still shows where scripts are stripped; a script swaps in the page's iframe,
    # whose document is the page.
    shown = page._repr_html_()
    assert shown.count("<img ") == 1 and "<template " in shown and "<script>" in shown
    srcdoc = shown.split('srcdoc="', 1)[1].split('"', 1)[0]
    assert html.unescape(srcdoc) == page.page
    assert 'sandbox="allow-scripts allow-downloads"' in shown
    # The scene's own inline form is the interactive figure (its middle), and a choice of none.
    assert "<iframe srcdoc=" in scene._repr_html_()
    bare = scene.interactive(fallback="none")._repr_html_()
    assert bare.startswith("<iframe ") and "<img" not in bare
    with pytest.raises(ValueError, match="fallback"):
        scene.interactive(fallback="gif")


def test_interactive_animation_keeps_the_video_beneath():
    scene = rotviz.Scene.preset("euler-sweep")
    shown = scene.animate("mp4", width=320, frames=6, interactive=True, progress=False)
    assert isinstance(shown, rotviz.Interactive)
    assert "<video " in shown.fallback and "<iframe srcdoc=" in shown._repr_html_()


def test_interactive_refuses_a_scene_that_does_not_stand_alone():
    mesh = rotviz.Scene.from_file(str(ROOT / "examples" / "l-bracket" / "l-bracket.toml"))
    with pytest.raises(ValueError, match="stand alone"):
        mesh.interactive()
    assert mesh._repr_html_() is None


def test_the_same_bad_value_meets_the_same_rule_as_on_the_command_line_and_the_service(tmp_path):
    """tests/knob_cases.json, the table the command line and the service are given
    (tests/serve/fronts.rs), through Python's keywords: the same rule, in the keywords' words."""
    table = json.loads((ROOT / "tests" / "knob_cases.json").read_text())["cases"]
    scene = rotviz.Scene.preset("euler-sweep")
    ints = {"frames", "quality", "loop"}

    def call(case):
        knob, value, fmt = case["knob"], case["value"], case["format"]
        out = str(tmp_path / f"out.{fmt}")
        if knob in ("frames", "fps", "quality", "hold", "loop"):
            keyword = "loops" if knob == "loop" else knob
            number = int(value) if knob in ints else float(value)
            return scene.animate(fmt, **{keyword: number}, progress=False)
        if knob == "still":
            return scene.still(float(value), out)
        if knob == "size":
            w, h = (int(v) for v in value.split("x"))
            return scene.still(1.0, out, width=w, height=h)
        if knob == "crop":
            return scene.still(1.0, out, crop=float(value))
        if knob == "width":
            return scene.still(1.0, out, print_width=value)
        return None  # scale and msaa have no keyword in Python

    tried = 0
    for case in table:
        try:
            made = call(case)
        except ValueError as e:
            message = str(e)
            assert case["rule"] in message, (case, message)
            assert "--" not in message, (case, message)
            tried += 1
            continue
        assert made is None, f"{case} was not refused"
    assert tried >= 11


def test_orientations_you_have_draw_as_the_command_lines_csv(tmp_path):
    """``Scene.from_orientations`` takes a scipy Rotation, quaternions in either order,
    matrices or Euler angles: the frames are the command line's for the same data as a CSV."""
    from scipy.spatial.transform import Rotation as R

    times = np.arange(0, 101) / 50.0
    spin = R.from_rotvec(np.outer(times, [0.3, 1.0, 2.0]))
    scene = rotviz.Scene.from_orientations(times, spin, name="spin")
    assert scene.duration == 2.0
    xyzw = spin.as_quat()
    csv = tmp_path / "spin.csv"
    csv.write_text("t,qx,qy,qz,qw\n" + "".join(",".join(repr(float(v)) for v in (t, x, y, z, w)) + "\n" for t, (x, y, z, w) in zip(times, xyzw)))
    toml = tmp_path / "spin.toml"
    toml.write_text('name = "spin"\n[body]\nhalf_extents = [0.6, 0.4, 0.15]\nmass = 1.0\n[motion]\ntype = "recorded"\nfile = "spin.csv"\n')
    theirs = tmp_path / "cli.png"
    cli("render", str(toml), "--still", "1.01", "--size", "320x180", "--quiet", "--out", str(theirs))
    ours = tmp_path / "ours.png"
    scene.still(1.01, str(ours), width=320, height=180)
    assert ours.read_bytes() == theirs.read_bytes()
    # The same motion from each form: A is R's transpose at every frame.
    a = scene.simulate()["A"]
    for other in (
        rotviz.Scene.from_orientations(times, xyzw, order="xyzw"),
        rotviz.Scene.from_orientations(times, matrices=spin.as_matrix()),
        rotviz.Scene.from_orientations(times, matrices=np.transpose(spin.as_matrix(), (0, 2, 1)), maps="space_to_body"),
        rotviz.Scene.from_orientations(times, euler=spin.as_euler("ZYX"), convention="zyx-passive"),
    ):
        assert np.abs(other.simulate()["A"] - a).max() < 1e-12
    exact = np.transpose(R.from_rotvec(np.outer(scene.simulate()["t"], [0.3, 1.0, 2.0])).as_matrix(), (0, 2, 1))
    assert np.abs(a - exact).max() < 1e-12
    with pytest.raises(ValueError, match="determinant"):
        rotviz.Scene.from_orientations([0, 1], matrices=[np.eye(3), np.diag([1.0, 1.0, -1.0])])
    with pytest.raises(rotviz.SceneError, match="time does not increase"):
        rotviz.Scene.from_orientations([0, 0], [[1, 0, 0, 0], [1, 0, 0, 0]])


def test_a_ulog_reads_as_pyulog_reads_it(tmp_path):
    """A ULog written from the format's specification is read by pyulog (PX4's own reader)
    and by rotviz alike: rotviz's A at each sample is that of pyulog's q (w, x, y, z)."""
    from pyulog import ULog

    def message(kind, payload):
        return struct.pack("<HB", len(payload), ord(kind)) + payload

    times = 20_000_000 + 10_000 * np.arange(101)
    angle = np.linspace(0.0, 2.0, 101)
    q = np.column_stack([np.cos(angle / 2), np.sin(angle / 2) * 0.6, np.zeros(101), np.sin(angle / 2) * 0.8]).astype(np.float32)
    data = b"ULog\x01\x12\x35\x01" + struct.pack("<Q", 0) + message("B", bytes(40))
    data += message("F", b"vehicle_attitude:uint64_t timestamp;float[4] q;")
    data += message("A", b"\x00\x00\x00vehicle_attitude")
    for t, row in zip(times, q):
        data += message("D", struct.pack("<HQ4f", 0, int(t), *row))
    log = tmp_path / "flight.ulg"
    log.write_bytes(data)
    theirs = ULog(str(log)).get_dataset("vehicle_attitude").data
    assert np.array_equal(theirs["timestamp"], times)
    pq = np.column_stack([theirs[f"q[{i}]"] for i in range(4)]).astype(float)
    scene = tmp_path / "flight.toml"
    scene.write_text('[body]\nhalf_extents = [0.6, 0.4, 0.15]\nmass = 1.0\n[motion]\ntype = "recorded"\nfile = "flight.ulg"\n[output]\nfps = 100.0\n')
    a = rotviz.Scene.from_file(str(scene)).simulate()["A"]
    assert a.shape == (101, 3, 3)
    from scipy.spatial.transform import Rotation as R

    # scipy takes x, y, z, w; its matrix takes body to space, A is its transpose.
    expected = np.transpose(R.from_quat(pq[:, [1, 2, 3, 0]]).as_matrix(), (0, 2, 1))
    assert np.abs(a - expected).max() < 1e-12


POSE_STAMPED = """std_msgs/Header header
geometry_msgs/Pose pose
================================================================================
MSG: std_msgs/Header
builtin_interfaces/Time stamp
string frame_id
================================================================================
MSG: builtin_interfaces/Time
int32 sec
uint32 nanosec
================================================================================
MSG: geometry_msgs/Pose
geometry_msgs/Point position
geometry_msgs/Quaternion orientation
================================================================================
MSG: geometry_msgs/Point
float64 x
float64 y
float64 z
================================================================================
MSG: geometry_msgs/Quaternion
float64 x
float64 y
float64 z
float64 w
"""

IMU = """std_msgs/Header header
geometry_msgs/Quaternion orientation
float64[9] orientation_covariance
geometry_msgs/Vector3 angular_velocity
float64[9] angular_velocity_covariance
geometry_msgs/Vector3 linear_acceleration
float64[9] linear_acceleration_covariance
================================================================================
MSG: std_msgs/Header
builtin_interfaces/Time stamp
string frame_id
================================================================================
MSG: builtin_interfaces/Time
int32 sec
uint32 nanosec
================================================================================
MSG: geometry_msgs/Quaternion
float64 x
float64 y
float64 z
float64 w
================================================================================
MSG: geometry_msgs/Vector3
float64 x
float64 y
float64 z
"""


ODOMETRY = """std_msgs/Header header
string child_frame_id
geometry_msgs/PoseWithCovariance pose
geometry_msgs/TwistWithCovariance twist
================================================================================
MSG: std_msgs/Header
builtin_interfaces/Time stamp
string frame_id
================================================================================
MSG: builtin_interfaces/Time
int32 sec
uint32 nanosec
================================================================================
MSG: geometry_msgs/PoseWithCovariance
geometry_msgs/Pose pose
float64[36] covariance
================================================================================
MSG: geometry_msgs/Pose
geometry_msgs/Point position
geometry_msgs/Quaternion orientation
================================================================================
MSG: geometry_msgs/Point
float64 x
float64 y
float64 z
================================================================================
MSG: geometry_msgs/Quaternion
float64 x
float64 y
float64 z
float64 w
================================================================================
MSG: geometry_msgs/TwistWithCovariance
geometry_msgs/Twist twist
float64[36] covariance
================================================================================
MSG: geometry_msgs/Twist
geometry_msgs/Vector3 linear
geometry_msgs/Vector3 angular
================================================================================
MSG: geometry_msgs/Vector3
float64 x
float64 y
float64 z
"""


POSE_WITH_COVARIANCE = "std_msgs/Header header\ngeometry_msgs/PoseWithCovariance pose\n" + ODOMETRY.split("geometry_msgs/TwistWithCovariance twist\n", 1)[1].split("================================================================================\nMSG: geometry_msgs/TwistWithCovariance")[0]


def test_an_mcap_recording_written_by_the_ros2_writer_is_drawn_sample_for_sample(tmp_path):
    """PoseStamped and Imu topics written by mcap-ros2-support's writer (zstd chunks, CDR):
    rotviz's A at each header stamp is that of the quaternion written; the IMU's angular
    velocity is the measured ω; a topic not there lists those there are."""
    from mcap_ros2.writer import Writer
    from scipy.spatial.transform import Rotation as R

    stamps = 1_700_000_000 * 10**9 + 20_000_000 * np.arange(51)
    spin = R.from_rotvec(np.outer(np.arange(51) * 0.02, [0.4, -1.0, 2.5]))
    q = spin.as_quat()  # x, y, z, w
    path = tmp_path / "run.mcap"
    with open(path, "wb") as f:
        writer = Writer(f)
        pose = writer.register_msgdef("geometry_msgs/msg/PoseStamped", POSE_STAMPED)
        imu = writer.register_msgdef("sensor_msgs/msg/Imu", IMU)
        odom = writer.register_msgdef("nav_msgs/msg/Odometry", ODOMETRY)
        covariance = writer.register_msgdef("geometry_msgs/msg/PoseWithCovarianceStamped", POSE_WITH_COVARIANCE)
        for k, stamp in enumerate(stamps):
            header = {"stamp": {"sec": int(stamp // 10**9), "nanosec": int(stamp % 10**9)}, "frame_id": "map"}
            x, y, z, w = (float(v) for v in q[k])
            orientation = {"x": x, "y": y, "z": z, "w": w}
            writer.write_message("/pose", pose, {"header": header, "pose": {"position": {"x": 1.0, "y": 2.0, "z": 3.0}, "orientation": orientation}}, log_time=int(stamp))
            writer.write_message("/imu", imu, {
                "header": header, "orientation": orientation, "orientation_covariance": [0.0] * 9,
                "angular_velocity": {"x": 0.4, "y": -1.0, "z": 2.5 + k / 100}, "angular_velocity_covariance": [0.0] * 9,
                "linear_acceleration": {"x": 0.0, "y": 0.0, "z": 9.8}, "linear_acceleration_covariance": [0.0] * 9,
            }, log_time=int(stamp))
            writer.write_message("/amcl_pose", covariance, {
                "header": header, "pose": {"pose": {"position": {"x": 1.0, "y": 2.0, "z": 3.0}, "orientation": orientation}, "covariance": [0.5] * 36},
            }, log_time=int(stamp))
            # The child frame's name first: its length moves every field after it.
            writer.write_message("/odom", odom, {
                "header": header, "child_frame_id": "base_link_" + "x" * (k % 5),
                "pose": {"pose": {"position": {"x": 1.0, "y": 2.0, "z": 3.0}, "orientation": orientation}, "covariance": [0.0] * 36},
                "twist": {"twist": {"linear": {"x": 0.0, "y": 0.0, "z": 0.0}, "angular": {"x": 0.1, "y": 0.2, "z": 0.3 + k / 100}}, "covariance": [0.0] * 36},
            }, log_time=int(stamp))
        writer.finish()
    exact = np.transpose(spin.as_matrix(), (0, 2, 1))
    for topic in ("/amcl_pose", "/odom", "/pose", "/imu"):
        scene = tmp_path / f"{topic[1:]}.toml"
        scene.write_text(f'[body]\nhalf_extents = [0.6, 0.4, 0.15]\nmass = 1.0\n[motion]\ntype = "recorded"\nfile = "run.mcap"\ntopic = "{topic}"\n[output]\nfps = 50.0\n')
        state = rotviz.Scene.from_file(str(scene)).simulate()
        assert state["A"].shape == (51, 3, 3)
        assert np.abs(state["A"] - exact).max() < 1e-12, topic
        if topic == "/odom":
            assert np.allclose(state["omega"][10], [0.1, 0.2, 0.4], atol=1e-12)
    assert np.allclose(state["omega"][10], [0.4, -1.0, 2.6], atol=1e-12)
    missing = tmp_path / "missing.toml"
    missing.write_text(scene.read_text().replace('"/imu"', '"/gps"'))
    with pytest.raises(rotviz.SceneError, match=r"no topic `/gps`; the file holds `/amcl_pose` \(geometry_msgs/msg/PoseWithCovarianceStamped\), `/imu` \(sensor_msgs/msg/Imu\), `/odom` \(nav_msgs/msg/Odometry\), `/pose`"):
        rotviz.Scene.from_file(str(missing))
    cut = tmp_path / "cut.mcap"
    cut.write_bytes(path.read_bytes()[: path.stat().st_size // 2])
    damaged = tmp_path / "cut.toml"
    damaged.write_text(scene.read_text().replace("run.mcap", "cut.mcap"))
    with pytest.raises(rotviz.SceneError, match="cut short or damaged after"):
        rotviz.Scene.from_file(str(damaged))


FORK_CASES = r'''
import concurrent.futures, multiprocessing, os, sys, threading, time
import numpy as np, rotviz

SCENE = rotviz.Scene.preset("euler-sweep")


def still(t):
    return SCENE.render(t, width=160, height=90)


def in_child(render):
    """Forks; the child renders and says whether its pixels are the parent's."""
    r, w = os.pipe()
    pid = os.fork()
    if pid == 0:
        os.write(w, b"1" if render() else b"0")
        os._exit(0)
    os.waitpid(pid, 0)
    return os.read(r, 1) == b"1"


case = sys.argv[1]
parent = still(1.0)  # the parent has opened its adapter
if case == "pool-executor":  # the default context: fork on Linux
    with concurrent.futures.ProcessPoolExecutor(2) as pool:
        assert np.array_equal(list(pool.map(still, [1.0, 2.0]))[0], parent)
elif case == "mp-pool":
    with multiprocessing.Pool(2) as pool:
        assert np.array_equal(pool.map(still, [1.0, 2.0])[0], parent)
elif case == "fork":
    assert in_child(lambda: np.array_equal(still(1.0), parent))
elif case == "fork-mid-render":
    stop = threading.Event()
    def busy():
        while not stop.is_set():
            still(1.5)
    thread = threading.Thread(target=busy)
    thread.start()
    time.sleep(0.3)
    try:
        assert in_child(lambda: np.array_equal(still(1.0), parent))
    finally:
        stop.set()
        thread.join()
elif case == "fork-animate":
    gif = SCENE.animate("gif", width=160, height=90, frames=6).data
    assert in_child(lambda: bytes(SCENE.animate("gif", width=160, height=90, frames=6).data) == bytes(gif))
print("ok")
'''


@pytest.mark.parametrize("case", ["pool-executor", "mp-pool", "fork", "fork-mid-render", "fork-animate"])
def test_a_process_forked_after_a_render_renders_and_never_hangs(tmp_path, case):
    """A child forked from a process that rendered (a process pool's default on Linux,
    os.fork, a fork while another thread renders) opens its own adapter and draws the
    parent's pixels; run in a process of its own under a timeout, so a hang fails."""
    script = tmp_path / "fork_case.py"
    script.write_text(FORK_CASES)
    out = subprocess.run([sys.executable, str(script), case], capture_output=True, text=True, timeout=30)
    assert out.returncode == 0 and out.stdout.strip() == "ok", out.stderr[-2000:]
