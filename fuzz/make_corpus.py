#!/usr/bin/env python3
"""Writes the fuzz targets' seeds (fuzz/seeds/TARGET/) from the repository's own
inputs: the presets, examples and hostile test scenes, the example mesh and logs (cut short:
libFuzzer mutates small inputs faster), a frame folder's manifest, the README's diff.toml, and
requests to the service (renders within the harness's limits, bad ones, the other routes).
A seed's name says where it came from. The campaign (campaign.sh) starts from the seeds and
fuzz/corpus/TARGET/ (what earlier campaigns found, minimised) and merges what it finds into the
latter. Also writes fuzz/dictionaries/TARGET.dict (the scene file's keys from
docs/scene.schema.json, the formats' keywords and magic numbers). The MCAP seeds need
`pip install mcap-ros2-support`.
"""
import io
import json
import pathlib
import shutil
import struct

root = pathlib.Path(__file__).resolve().parent.parent
corpus = root / "fuzz" / "seeds"


def put(target, name, data):
    folder = corpus / target
    folder.mkdir(parents=True, exist_ok=True)
    (folder / name).write_bytes(data if isinstance(data, bytes) else data.encode())


def head_lines(path, n):
    return "".join(path.read_text().splitlines(keepends=True)[:n])


def scenes():
    for folder in ["scenes", "examples", "tests/hostile"]:
        for path in sorted((root / folder).rglob("*.toml")):
            text = path.read_text()
            if len(text) <= 8192:
                put("scene", path.name, text)


def binary_stl(triangles):
    out = io.BytesIO()
    out.write(b"rotviz fuzz seed".ljust(80, b" "))
    out.write(struct.pack("<I", len(triangles)))
    for t in triangles:
        out.write(struct.pack("<3f", 0, 0, 0))
        for v in t:
            out.write(struct.pack("<3f", *v))
        out.write(b"\0\0")
    return out.getvalue()


def tetrahedron():
    a, b, c, d = (0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)
    return [(a, c, b), (a, b, d), (a, d, c), (b, c, d)]


def meshes():
    # The first byte picks the file name: even .stl, odd .obj.
    tris = tetrahedron()
    put("mesh", "tetrahedron-stl", b"\0" + binary_stl(tris))
    ascii_stl = "solid t\n" + "".join(
        "facet normal 0 0 0\nouter loop\n"
        + "".join(f"vertex {x} {y} {z}\n" for x, y, z in t)
        + "endloop\nendfacet\n"
        for t in tris
    ) + "endsolid t\n"
    put("mesh", "tetrahedron-ascii-stl", b"\0" + ascii_stl.encode())
    obj = (root / "examples/l-bracket/l-bracket.obj").read_bytes()
    put("mesh", "l-bracket-obj", b"\1" + obj)
    # The same bracket as a binary STL, from the OBJ's faces (fan-triangulated).
    vertices, faces = [], []
    for line in obj.decode().splitlines():
        parts = line.split()
        if parts and parts[0] == "v":
            vertices.append(tuple(float(p) for p in parts[1:4]))
        elif parts and parts[0] == "f":
            idx = [int(p.split("/")[0]) - 1 for p in parts[1:]]
            faces += [(idx[0], idx[k], idx[k + 1]) for k in range(1, len(idx) - 1)]
    put("mesh", "l-bracket-stl", b"\0" + binary_stl([[vertices[i] for i in f] for f in faces]))
    put("mesh", "obj-with-normals-and-groups", b"\1" + b"o part\ng side\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nvn 0 0 1\nvt 0 0\nf 1/1/1 3/1/1 2/1/1\nf 1//1 2//1 4//1\nf 1 4 3\nf 2 3 4\n")


def logs():
    # The first byte picks the file name: 0 .csv, 1 .tum, 2 .txt, 3 .ulg, 4 .mcap, 5 .aem.
    rec = root / "examples/recorded"
    # PX4's columns need the scene to name them; a log alone is read by the default names.
    put("log", "px4-columns-csv", b"\0" + head_lines(rec / "flip.csv", 40).encode())
    put("log", "flip-csv", b"\0" + (
        "time,qw,qx,qy,qz,wx,wy,wz\n"
        + "".join(f"{k * 0.02:.2f},{(1 - (k / 200) ** 2) ** 0.5:.6f},0,0,{k / 200:.6f},0,0,0.5\n" for k in range(30))
    ).encode())
    put("log", "camera-tum", b"\1" + head_lines(rec / "camera.tum", 40).encode())
    put("log", "euroc-csv", b"\0" + (
        "#timestamp [ns],p_RS_R_x [m],p_RS_R_y [m],p_RS_R_z [m],q_RS_w [],q_RS_x [],q_RS_y [],q_RS_z []\n"
        + "".join(f"{1403636579758555392 + k * 5000000},0,0,0,1,0,0,{k / 1000}\n" for k in range(20))
    ).encode())
    put("log", "slew-aem", b"\5" + head_lines(rec / "slew.aem", 60).encode())
    put("log", "flip-ulg", b"\3" + ulog(40))
    try:
        from mcap_ros2.writer import Writer
        from mcap.writer import CompressionType
    except ImportError:
        print("no mcap-ros2-support: the MCAP seeds are left as they are")
        return
    pose_def = "std_msgs/Header header\nPose pose\n================================================================================\nMSG: std_msgs/Header\nbuiltin_interfaces/Time stamp\nstring frame_id\n================================================================================\nMSG: builtin_interfaces/Time\nint32 sec\nuint32 nanosec\n================================================================================\nMSG: geometry_msgs/Pose\nPoint position\nQuaternion orientation\n================================================================================\nMSG: geometry_msgs/Point\nfloat64 x\nfloat64 y\nfloat64 z\n================================================================================\nMSG: geometry_msgs/Quaternion\nfloat64 x 0\nfloat64 y 0\nfloat64 z 0\nfloat64 w 1\n"
    for name, compression in [("pose-mcap", CompressionType.NONE), ("pose-zstd-mcap", CompressionType.ZSTD)]:
        out = io.BytesIO()
        writer = Writer(out, compression=compression)
        schema = writer.register_msgdef("geometry_msgs/msg/PoseStamped", pose_def)
        for k in range(8):
            stamp = 1_700_000_000 * 10**9 + 20_000_000 * k
            header = {"stamp": {"sec": stamp // 10**9, "nanosec": stamp % 10**9}, "frame_id": "map"}
            a = k / 100
            pose = {"position": {"x": 0.0, "y": 0.0, "z": 0.0}, "orientation": {"x": 0.0, "y": 0.0, "z": a, "w": (1 - a * a) ** 0.5}}
            writer.write_message("/pose", schema, {"header": header, "pose": pose}, log_time=stamp)
        writer.finish()
        put("log", name, b"\4" + out.getvalue())


def ulog(samples):
    """A ULog as examples/recorded/make.py writes flip.ulg (PX4's format), `samples` long."""
    def message(kind, payload):
        return struct.pack("<HB", len(payload), ord(kind)) + payload
    log = b"ULog\x01\x12\x35\x01" + struct.pack("<Q", 0) + message("B", bytes(40))
    log += message("F", b"vehicle_attitude:uint64_t timestamp;float[4] q;")
    log += message("F", b"vehicle_angular_velocity:uint64_t timestamp;float[3] xyz;")
    log += message("A", b"\x00\x00\x00vehicle_attitude")
    log += message("A", b"\x00\x01\x00vehicle_angular_velocity")
    for k in range(samples):
        stamp = 20_000_000 + 4000 * k
        a = k / 500
        log += message("D", struct.pack("<HQ4f", 0, stamp, (1 - a * a) ** 0.5, 0.0, 0.0, a))
        log += message("D", struct.pack("<HQ3f", 1, stamp, 0.0, 0.0, 0.4))
    return log


def manifests():
    frame = {"file": "frame_00000.png", "t": 0.0, "sha256": "0" * 64, "bytes": 10}
    base = {
        "rotviz_version": "0.1.0", "scene": "euler-sweep", "scene_origin": "preset:euler-sweep",
        "scene_sha256": "ab" * 32, "frame_count": 3, "fps": 30.0, "size": [2, 2], "msaa": 4,
        "adapter": "tiny-skia", "backend": "cpu", "hold": 1.0, "complete": False,
        "frames": [frame],
    }
    put("manifest", "partial.json", json.dumps(base, indent=2))
    put("manifest", "complete.json", json.dumps(dict(base, complete=True, frame_count=1)))
    put("manifest", "shard.json", json.dumps(dict(base, shard={"index": 2, "count": 3})))
    put("manifest", "no-hold.json", json.dumps({k: v for k, v in base.items() if k != "hold"}))
    put("manifest", "many-frames.json", json.dumps(dict(base, frame_count=10**12, fps=1e-300)))
    put("manifest", "not-a-manifest.json", "[1, 2, 3]")


def diff_configs():
    readme = (root / "README.md").read_text()
    start = readme.index("```toml\n[[mask]]")
    block = readme[start + 8 : readme.index("```", start + 8)]
    put("diff_config", "readme.toml", block)
    put("diff_config", "rect.toml", '[[mask]]\nrect = [0, 0, 1, 1]\n')
    put("diff_config", "fraction.toml", '[[mask]]\nfiles = "frame_?????.png"\nfraction = [0.5, 0.5, 0.5, 0.5]\n')
    put("diff_config", "tolerance.toml", '[[tolerance]]\nfiles = "*"\nexact = true\nthreshold = 0\n')
    put("diff_config", "bad-both.toml", '[[mask]]\nrect = [0, 0, 1, 1]\nfraction = [0, 0, 1, 1]\n')
    put("diff_config", "empty.toml", "")


def request(method, target, body=b"", headers=None):
    """One HTTP/1.1 request as a client writes it."""
    lines = [f"{method} {target} HTTP/1.1", "Host: rotviz"]
    for name, value in (headers or {}).items():
        lines.append(f"{name}: {value}")
    if body or method == "POST":
        lines.append(f"Content-Length: {len(body)}")
    return ("\r\n".join(lines) + "\r\n\r\n").encode() + body


def http_requests():
    # Renders small enough for the harness's limits (320x180, 6 frames), of short scenes.
    toml = {"Content-Type": "application/toml"}
    sweep = (root / "scenes/euler-sweep.toml").read_bytes()
    top = (root / "scenes/heavy-top.toml").read_bytes()
    put("http", "still-png", request("POST", "/v1/render?still=1&size=160x90", sweep, toml))
    put("http", "still-svg", request("POST", "/v1/render?still=0.5&format=svg&size=160x90", top, toml))
    put("http", "sheet", request("POST", "/v1/render?sheet=2x2&size=80x45", sweep, toml))
    put("http", "apng-frames", request("POST", "/v1/render?frames=4&size=64x36", sweep, toml))
    put("http", "gif-manifest", request("POST", "/v1/render?frames=3&size=64x36&format=gif&manifest=1", sweep, toml))
    put("http", "bad-scene", request("POST", "/v1/render?still=0", b"[body]\nhalf_extents = [1, 2]\n", toml))
    put("http", "tex-format", request("POST", "/v1/render?format=tex&frames=3&size=64x36", sweep, toml))
    put("http", "over-the-cap", request("POST", "/v1/render?frames=100&size=1280x720", sweep, toml))
    put("http", "chunked", (
        "POST /v1/render?still=0&size=64x36 HTTP/1.1\r\nHost: rotviz\r\nContent-Type: application/toml\r\n"
        "Transfer-Encoding: chunked\r\n\r\n"
    ).encode() + f"{len(sweep):x}\r\n".encode() + sweep + b"\r\n0\r\n\r\n")
    put("http", "presets", request("GET", "/v1/presets"))
    put("http", "preset", request("GET", "/v1/presets/heavy-top"))
    put("http", "health-and-metrics", request("GET", "/healthz") + request("GET", "/metrics"))
    put("http", "playground-304", request("GET", "/assets/viewer.js", headers={"If-None-Match": '"x"'}))
    put("http", "json-body", request("POST", "/v1/render?still=0", b"{}", {"Content-Type": "application/json"}))
    put("http", "head-unknown", request("HEAD", "/nowhere") + request("DELETE", "/v1/render"))


def dictionary(target, tokens):
    """fuzz/dictionaries/TARGET.dict: libFuzzer's tokens to splice into inputs."""
    folder = root / "fuzz" / "dictionaries"
    folder.mkdir(exist_ok=True)
    lines = []
    for token in sorted(set(tokens)):
        escaped = "".join(c if 32 <= ord(c) < 127 and c not in '"\\' else f"\\x{ord(c):02x}" for c in token)
        lines.append(f'"{escaped}"')
    (folder / f"{target}.dict").write_text("\n".join(lines) + "\n")


def dictionaries():
    schema = json.loads((root / "docs/scene.schema.json").read_text())
    words = set()

    def walk(node):
        if isinstance(node, dict):
            for key, value in node.items():
                if key == "properties" and isinstance(value, dict):
                    words.update(value)
                if key == "enum" and isinstance(value, list):
                    words.update(f'"{v}"' for v in value if isinstance(v, str))
                walk(value)
        elif isinstance(node, list):
            for item in node:
                walk(item)

    walk(schema)
    tables = ["[body]", "[motion]", "[output]", "[figure]", "[figure.style]", "[[body.parts]]",
              "[[figure.annotations]]", "[[figure.panels]]", "[figure.view]"]
    values = [" = ", "true", "false", "nan", "inf", "-inf", "1e308", "[0.0, 0.0, 1.0]", '"#ff8800"']
    dictionary("scene", list(words) + tables + values)
    dictionary("mesh", ["solid ", "facet normal ", "outer loop", "vertex ", "endloop", "endfacet",
                        "endsolid", "v ", "vn ", "vt ", "f ", "o ", "g ", "usemtl ", "/", "//",
                        "\x00\x00\x00\x00", "\xff\xff\xff\x7f", "1e38", "nan"])
    aem = [line.split("=")[0].strip() for line in (root / "examples/recorded/slew.aem").read_text().splitlines()
           if line and not line[0].isdigit()]
    dictionary("log", aem + ["#timestamp", "time", "qw", "qx", "qy", "qz", "wx", "wy", "wz", ",", ";",
                             "ULog\x01\x12\x35\x01", "\x89MCAP0\r\n", "vehicle_attitude",
                             "uint64_t timestamp;", "float[4] q;", "geometry_msgs/msg/PoseStamped",
                             "sensor_msgs/msg/Imu", "nav_msgs/msg/Odometry"])
    dictionary("manifest", [f'"{k}"' for k in ["rotviz_version", "scene", "scene_origin", "scene_sha256",
                            "frame_count", "fps", "size", "msaa", "adapter", "backend", "hold",
                            "complete", "frames", "shard", "index", "count", "file", "t", "sha256"]]
               + ["frame_00000.png", "../", "1e308", "-1", "null", "true", "{}", "[]"])
    dictionary("http", ["GET ", "POST ", "HEAD ", "PUT ", " HTTP/1.1\r\n", " HTTP/1.0\r\n", "\r\n", ": ",
                        "/v1/render", "/v1/presets", "/v1/presets/", "/healthz", "/metrics", "/assets/viewer.js",
                        "/assets/rotviz-viewer.wasm", "?", "&", "=", "%", "Host", "Content-Type", "Content-Length",
                        "Content-Encoding", "Transfer-Encoding", "chunked", "Connection", "close", "keep-alive",
                        "Expect", "100-continue", "If-None-Match", "Accept", "application/toml",
                        "application/json", "gzip"]
               + [k + "=" for k in ["format", "still", "sheet", "frames", "size", "fps", "scale", "hold", "loop",
                                    "quality", "text_as_paths", "msaa", "manifest"]]
               + ["png", "svg", "pdf", "apng", "gif", "mp4", "webm", "mov", "tex", "64x36", "1e308", "-1", "nan"])
    dictionary("diff_config", ["[[mask]]", "[[tolerance]]", "files", "rect", "fraction", "flip_mean",
                               "flip_level", "flip_pixels", "threshold", "exact", "*", "?", "frame_*.png",
                               " = ", "[0, 0, 1, 1]", "1e308", "-1", "nan"])


if __name__ == "__main__":
    for target in ["scene", "mesh", "log", "manifest", "diff_config", "http"]:
        shutil.rmtree(corpus / target, ignore_errors=True)
    scenes(); meshes(); logs(); manifests(); diff_configs(); http_requests(); dictionaries()
    for folder in sorted(corpus.iterdir()):
        files = list(folder.iterdir())
        print(f"{folder.name}: {len(files)} seeds, {sum(f.stat().st_size for f in files)} bytes")
