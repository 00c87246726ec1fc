#!/usr/bin/env python3
"""Bad inputs against loom_sim and loom_flight, as a new user would hand them over.

Hand-made cases (each kind of defect the hardening covers: damaged frames,
FIFOs and devices where a file is read or written, unwritable outputs and
failed writes, two runs on one output folder or socket, overflowing and
hexadecimal numbers, repeated and conflicting options, bad options, the
messages' terms) and mutated recordings (bytes flipped, cut, inserted at
random in a small valid recording, from a seed), replayed by loom_sim and,
when given, by loom_flight. Every case runs with a time limit and is classed:

  hang     the time limit ran out
  crash    killed by a signal (or a sanitizer's report on stderr)
  silent   a refusal expected, but exit status 0 or nothing on stderr;
           or exit 0 with a result that does not account for every frame
  unclear  refused, but the message does not name what it should (the
           file, option or key and its limit, the failing call's reason) or
           names an internal identifier (cap::k..., a struct field)
  ok       the documented answer: refused with a message naming the
           file / option / key, or accepted (a valid but unusual input)

Usage: bad_inputs.py LOOM_SIM [LOOM_FLIGHT] [--mutations N] [--seed S] [--timeout S]
Without LOOM_FLIGHT the loom_flight cases are left out (and said so).
Exit status 0 only when every case is ok. docs/data-formats.md,
docs/onboard.md and README.md ("Every command checks its whole command
line") say what each answer should be.
"""
import os
import random
import re
import resource
import shutil
import signal
import socket
import stat
import subprocess
import sys
import tempfile
import time

W, H, FRAMES = 96, 72, 8


def pgm(w, h, seed, maxval_line=b"255\n", comment=b""):
    rng = random.Random(seed)
    pixels = bytes(rng.randrange(40, 200) for _ in range(w * h))
    return b"P5\n" + comment + b"%d %d\n" % (w, h) + maxval_line + pixels


def write_recording(folder, frames=FRAMES, w=W, h=H):
    os.makedirs(folder, exist_ok=True)
    for n in range(frames):
        with open(os.path.join(folder, "frame_%d.pgm" % n), "wb") as f:
            f.write(pgm(w, h, n))
    return folder


# Internal identifiers a message must not show the user instead of the
# option or key and its limit (README.md, "Every command checks ...").
INTERNAL = re.compile(r"cap::k|kMax[A-Z]|end_distance_m|start_distance_m|camera_fov_diag_deg|refused its configuration")

# A write fails half way, as on a full disk: the file size limit (EFBIG,
# "File too large"; SIGXFSZ ignored so the call fails instead of killing).
# The limit is below the header lines of detections.csv and commands.csv.
FSIZE_LIMIT_BYTES = 64


def limit_file_size():
    signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
    resource.setrlimit(resource.RLIMIT_FSIZE, (FSIZE_LIMIT_BYTES, FSIZE_LIMIT_BYTES))


class Runner:
    def __init__(self, loom_sim, loom_flight, timeout_s, work):
        self.loom_sim, self.loom_flight, self.timeout_s, self.work = loom_sim, loom_flight, timeout_s, work
        self.rows = []  # (kind, name, verdict, detail)

    def run(self, args, flight=False, limit_size=False, timeout_s=None):
        binary = self.loom_flight if flight else self.loom_sim
        try:
            p = subprocess.run([binary] + args, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                               timeout=timeout_s or self.timeout_s, cwd=self.work,
                               preexec_fn=limit_file_size if limit_size else None, restore_signals=not limit_size)
            return p.returncode, p.stdout.decode(errors="replace"), p.stderr.decode(errors="replace")
        except subprocess.TimeoutExpired:
            return None, "", ""

    def start(self, args, flight=False):
        """A run left going in the background (another run on the same folder or socket)."""
        binary = self.loom_flight if flight else self.loom_sim
        return subprocess.Popen([binary] + args, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, cwd=self.work)

    def record(self, kind, name, verdict, detail=""):
        self.rows.append((kind, name, verdict, detail))

    def classify(self, rc, err):
        if rc is None:
            return "hang"
        if rc < 0 or "AddressSanitizer" in err or "runtime error:" in err:
            return "crash"
        return None

    def expect_refusal(self, kind, name, args, must_name=None, flight=False, must_match=None, limit_size=False,
                       check=None, timeout_s=None):
        """Refused: non-zero status and a message naming `must_name` (a text or a list of texts, all needed)
        and matching the regular expression `must_match` when given, with no internal identifier;
        `check(rc, out, err)` (when given) holds too."""
        rc, out, err = self.run(args, flight=flight, limit_size=limit_size, timeout_s=timeout_s)
        verdict = self.classify(rc, err)
        if verdict is None:
            names = [] if must_name is None else [must_name] if isinstance(must_name, str) else must_name
            if rc == 0 or not err.strip():
                verdict = "silent"
            elif any(n not in err for n in names) or (must_match and not re.search(must_match, err)):
                verdict = "unclear"
            elif INTERNAL.search(err):
                verdict = "unclear"
            elif check is not None and not check(rc, out, err):
                verdict = "silent"
            else:
                verdict = "ok"
        self.record(kind, name, verdict, (err.strip().splitlines() or [""])[-1][:150] if verdict != "hang" else "")

    def expect_accept(self, kind, name, args, check=None, flight=False):
        """Accepted: exit 0, and `check(out_text)` (when given) holds."""
        rc, out, err = self.run(args, flight=flight)
        verdict = self.classify(rc, err)
        if verdict is None:
            verdict = "ok" if rc == 0 and (check is None or check(out)) else "silent"
        self.record(kind, name, verdict, (err.strip().splitlines() or out.strip().splitlines() or [""])[-1][:150])


def replay_args(rec, out, *extra):
    return ["replay", "--recording", rec, "--out", out, "--no-pictures"] + list(extra)


def scenario_text(**changes):
    lines = {
        "scenario": "scenario straight", "name": "name bad", "environment": "environment indoor",
        "camera": "camera width=160 height=120 fps=30 fov_diag_deg=92",
        "room": "room min_x=-4 max_x=22 half_width=5 ceiling=3.5",
        "speed": "speed cruise_mps=2", "start": "start x=0 y=0 altitude=1.5 yaw_deg=0",
        "waypoint": "waypoint x=4 y=0 altitude=1.5", "timeout_s": "timeout_s 3",
        "sensor": "sensor noise_sigma=2 blur_samples=1 exposure_s=0.01",
    }
    lines.update(changes)
    return "\n".join(lines.values()) + "\n"


def hand_made(r):
    w = r.work
    good = write_recording(os.path.join(w, "good"))

    def variant(name, frame_index, data):
        folder = os.path.join(w, name)
        shutil.copytree(good, folder)
        with open(os.path.join(folder, "frame_%d.pgm" % frame_index), "wb") as f:
            f.write(data)
        return folder

    frame = pgm(W, H, 3)
    r.expect_refusal("frame", "truncated frame", replay_args(variant("trunc", 3, frame[:-10]), w + "/o1"), "frame_3.pgm")
    r.expect_refusal("frame", "one byte too many", replay_args(variant("extra", 3, frame + b"\0"), w + "/o2"), "frame_3.pgm")
    r.expect_refusal("frame", "CRLF after maxval", replay_args(variant("crlf", 3, pgm(W, H, 3, b"255\r\n")), w + "/o3"), "frame_3.pgm")
    r.expect_refusal("frame", "wrong size", replay_args(variant("size", 3, pgm(W + 2, H, 3)), w + "/o4"), "frame_3.pgm")
    r.expect_refusal("frame", "garbage bytes", replay_args(variant("garbage", 3, os.urandom(500)), w + "/o5"), "frame_3.pgm")
    r.expect_refusal("frame", "empty file", replay_args(variant("empty", 3, b""), w + "/o6"), "frame_3.pgm")
    r.expect_refusal("frame", "maxval 65535", replay_args(variant("deep", 3, pgm(W, H, 3, b"65535\n")), w + "/o7"), "frame_3.pgm")
    all_bad = os.path.join(w, "all_bad")
    os.makedirs(all_bad)
    for n in range(FRAMES):
        with open(os.path.join(all_bad, "frame_%d.pgm" % n), "wb") as f:
            f.write(pgm(W, H, n)[:-1])
    r.expect_refusal("frame", "every frame truncated", replay_args(all_bad, w + "/o8"), "frame_0.pgm")
    r.expect_refusal("frame", "every frame truncated, --skip-bad-frames",
                     replay_args(all_bad, w + "/o9", "--skip-bad-frames"), "frame_0.pgm")
    r.expect_accept("frame", "a bad frame with --skip-bad-frames",
                    replay_args(variant("skip", 3, frame[:-10]), w + "/o10", "--skip-bad-frames"))
    r.expect_accept("frame", "header comment of 600 bytes",
                    replay_args(variant("comment", 3, pgm(W, H, 3, comment=b"#" + b"c" * 600 + b"\n")), w + "/o11"))
    r.expect_refusal("frame", "frames of 24x24 (under the detector's smallest)",
                     replay_args(write_recording(os.path.join(w, "tiny"), 4, 24, 24), w + "/o12"),
                     ["region of interest", "16x16 px"])
    r.expect_refusal("recording", "not a folder", replay_args(os.path.join(good, "frame_0.pgm"), w + "/o13"))
    r.expect_refusal("recording", "a folder with no frames", replay_args(os.path.join(w, "o1"), w + "/o14"))
    # FIFOs where a frame, labels.txt or timestamps.txt should be: refused, never a blocking open.
    for name, file in (("frame", "frame_5.pgm"), ("labels", "labels.txt"), ("timestamps", "timestamps.txt")):
        folder = os.path.join(w, "fifo_" + name)
        shutil.copytree(good, folder)
        path = os.path.join(folder, file)
        if os.path.exists(path):
            os.remove(path)
        os.mkfifo(path)
        r.expect_refusal("recording", "FIFO as " + file, replay_args(folder, w + "/o_fifo_" + name), file)
    labels = os.path.join(w, "labels_bad")
    shutil.copytree(good, labels)
    with open(os.path.join(labels, "labels.txt"), "w") as f:
        f.write("0\n1\nx\n")
    r.expect_refusal("recording", "labels.txt with a word", replay_args(labels, w + "/o15"), "labels.txt")
    stamps = os.path.join(w, "stamps_bad")
    shutil.copytree(good, stamps)
    with open(os.path.join(stamps, "timestamps.txt"), "w") as f:
        f.write("".join("%f\n" % (0.1 * n) for n in range(FRAMES - 2)) + "nan\n0.0\n")
    r.expect_refusal("recording", "timestamps.txt with nan and a step back", replay_args(stamps, w + "/o16"),
                     "timestamps.txt")

    # Outputs that cannot be written: named, before the run where possible.
    out_csv_dir = os.path.join(w, "o_csvdir")
    os.makedirs(os.path.join(out_csv_dir, "commands.csv"))
    r.expect_refusal("output", "commands.csv is a folder", replay_args(good, out_csv_dir), "commands.csv")
    if os.path.exists("/dev/full"):
        out_full = os.path.join(w, "o_full")
        os.makedirs(out_full)
        os.symlink("/dev/full", os.path.join(out_full, "detections.csv"))
        r.expect_refusal("output", "detections.csv is /dev/full (a device)", replay_args(good, out_full),
                         ["detections.csv", "not a regular file"])
    ro = os.path.join(w, "o_readonly")
    os.makedirs(ro)
    os.chmod(ro, stat.S_IRUSR | stat.S_IXUSR)
    if os.geteuid() != 0:  # root writes anyway
        r.expect_refusal("output", "read-only output folder", replay_args(good, ro), "o_readonly")
    blocker = os.path.join(w, "a_file")
    open(blocker, "w").close()
    scn = os.path.join(w, "ok.scn")
    with open(scn, "w") as f:
        f.write(scenario_text())
    r.expect_refusal("output", "fly --out under a file", ["fly", "--scenario", scn, "--out", blocker + "/x"], "a_file")
    r.expect_refusal("output", "campaign --out under a file",
                     ["campaign", "--flights", "2", "--seed", "1", "--out", blocker + "/x"], "a_file")

    more_outputs(r, good, scn)

    # Numbers from the user.
    def scenario_case(name, must_name, **changes):
        # Every scenario error names FILE:LINE (docs/scenario-format.md).
        path = os.path.join(w, "scn_%d.scn" % len(r.rows))
        with open(path, "w") as f:
            f.write(scenario_text(**changes))
        r.expect_refusal("number", name, ["fly", "--scenario", path, "--out", w + "/fly_%d" % len(r.rows)], must_name,
                         must_match=re.escape(os.path.basename(path)) + r":\d+: ")

    scenario_case("scenario timeout_s 7.2e7", "timeout_s", timeout_s="timeout_s 7.2e7")
    scenario_case("scenario fps=1e-300", "fps", camera="camera width=160 height=120 fps=1e-300 fov_diag_deg=92")
    scenario_case("scenario fps=nan", "fps", camera="camera width=160 height=120 fps=nan fov_diag_deg=92")
    scenario_case("scenario width=1e12", "width", camera="camera width=1e12 height=120 fps=30 fov_diag_deg=92")
    scenario_case("scenario fov_diag_deg=180", "fov_diag_deg", camera="camera width=160 height=120 fps=30 fov_diag_deg=180")
    scenario_case("scenario blur_samples=65", "blur_samples", sensor="sensor noise_sigma=2 blur_samples=65 exposure_s=0.01")
    scenario_case("scenario altitude above the ceiling", "altitude", start="start x=0 y=0 altitude=3.6 yaw_deg=0")
    scenario_case("scenario unknown key", "spede", speed="spede cruise_mps=2")
    scenario_case("scenario fov_diag_deg=175 (beyond the renderer's 170)", "fov_diag_deg",
                  camera="camera width=160 height=120 fps=30 fov_diag_deg=175")
    scenario_case("scenario the old key fov_deg=92", "fov_diag_deg", camera="camera width=160 height=120 fps=30 fov_deg=92")
    scenario_case("scenario hexadecimal fps=0x1e", "fps", camera="camera width=160 height=120 fps=0x1e fov_diag_deg=92")
    r.expect_refusal("number", "replay --fps 1e-300", replay_args(good, w + "/o17", "--fps", "1e-300"), "--fps")
    r.expect_refusal("number", "replay --fps inf", replay_args(good, w + "/o18", "--fps", "inf"), "--fps")

    # Options.
    r.expect_refusal("option", "--fps abc", replay_args(good, w + "/o19", "--fps", "abc"), "--fps")
    r.expect_refusal("option", "--fps without a value", replay_args(good, w + "/o20", "--fps"), "--fps")
    r.expect_refusal("option", "intruders --width abc", ["intruders", "--out", w + "/i1", "--width", "abc"], "--width")
    r.expect_refusal("option", "unknown --fsp 10", replay_args(good, w + "/o21", "--fsp", "10"), "--fps")
    r.expect_refusal("option", "unknown --no-picture", replay_args(good, w + "/o22", "--no-picture"), "--no-pictures")
    r.expect_refusal("option", "--ratio 5", replay_args(good, w + "/o23", "--ratio", "5"), "--ratio")
    r.expect_refusal("option", "--camera-fov-diag-deg 500",
                     replay_args(good, w + "/o24", "--camera-fov-diag-deg", "500"), "--camera-fov-diag-deg")
    r.expect_refusal("option", "the old name --camera-fov-deg 92", replay_args(good, w + "/o24b", "--camera-fov-deg", "92"),
                     "--camera-fov-diag-deg")
    r.expect_refusal("option", "bench --frames -5", ["bench", "--frames", "-5"], "--frames")
    r.expect_refusal("option", "campaign --print-flight 1e12",
                     ["campaign", "--flights", "2", "--seed", "1", "--out", w + "/c1", "--print-flight", "1e12"],
                     "--print-flight")
    r.expect_refusal("option", "campaign --flights 1.9", ["campaign", "--flights", "1.9", "--seed", "1", "--out", w + "/c2"],
                     "--flights")
    r.expect_refusal("option", "an unknown command", ["replai"], "replay")

    more_options(r, good, scn)

    # Valid but unusual: accepted.
    r.expect_accept("valid", "a plain replay", replay_args(good, w + "/o25"))
    r.expect_accept("valid", "--help", ["--help"])


def fifo(path):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    os.mkfifo(path)
    return path


def more_outputs(r, good, scn):
    """FIFOs where loom_sim reads or writes, failed writes with their reason, two runs on one folder or socket."""
    w = r.work
    r.expect_refusal("hang", "fly --scenario FIFO", ["fly", "--scenario", fifo(w + "/fifo.scn"), "--out", w + "/h1"],
                     ["fifo.scn", "not a regular file (a FIFO)"])
    for name in ("detections.csv", "commands.csv", "tracks.csv"):
        out = w + "/h_" + name
        fifo(out + "/" + name)
        r.expect_refusal("hang", "replay writes %s to a FIFO" % name, replay_args(good, out),
                         [name, "not a regular file (a FIFO)"])
    for name in ("events.log", "trajectory.csv", "top.svg", "budget.txt"):
        out = w + "/hf_" + name
        fifo(out + "/" + name)
        r.expect_refusal("hang", "fly writes %s to a FIFO" % name, ["fly", "--scenario", scn, "--out", out, "--quiet"],
                         [name, "not a regular file (a FIFO)"])
    out = w + "/h_sitl"
    fifo(out + "/events.log")
    r.expect_refusal("hang", "sitl writes events.log to a FIFO",
                     ["sitl", "--autopilot", "px4", "--scenario", scn, "--out", out, "--no-flight-binary"],
                     ["events.log", "not a regular file (a FIFO)"])
    out = w + "/h_enc"
    fifo(out + "/encounters.csv")
    r.expect_refusal("hang", "encounters writes encounters.csv to a FIFO", ["encounters", "--n", "1", "--out", out],
                     ["encounters.csv", "not a regular file (a FIFO)"])
    textures = w + "/tex_fifo"
    fifo(textures + "/aero3.pgm")  # the scenario's ground
    r.expect_refusal("hang", "fly --textures with a FIFO aero3.pgm", ["fly", "--scenario", scn, "--out", w + "/h2",
                                                                     "--quiet", "--textures", textures],
                     ["aero3.pgm", "not a regular file (a FIFO)"])

    # A write that fails half way (a file size limit, as a full disk would): a
    # non-zero status and the failing call's reason, named with the file.
    r.expect_refusal("output", "replay on a full disk (file size limit)", replay_args(good, w + "/full1"),
                     ["detections.csv", "File too large"], limit_size=True)
    r.expect_refusal("output", "encounters on a full disk (file size limit)",
                     ["encounters", "--n", "1", "--seed", "1", "--out", w + "/full2"], ["encounters", "File too large"],
                     limit_size=True, timeout_s=max(r.timeout_s, 120))
    if os.path.exists("/dev/full"):
        out = w + "/full3"
        os.makedirs(out)
        os.symlink("/dev/full", out + "/encounters.csv")
        r.expect_refusal("output", "encounters.csv is /dev/full", ["encounters", "--n", "1", "--out", out],
                         ["encounters.csv", "not a regular file (a device)"])

    # Two runs at once: a sitl (real time, so it lasts) holds its --out and its
    # --frames-socket; a second run on either is refused, the first keeps its files.
    shared = w + "/sitl_a"
    sock = w + "/frames.sock"
    first = r.start(["sitl", "--autopilot", "px4", "--scenario", scn, "--out", shared, "--no-flight-binary",
                     "--frames-socket", sock, "--link-port", "14601", "--timeout-s", "30"])
    deadline = time.time() + 10
    while not os.path.exists(sock) and time.time() < deadline and first.poll() is None:
        time.sleep(0.05)
    if os.path.exists(sock) and first.poll() is None:
        r.expect_refusal("output", "a second run on an --out in use", replay_args(good, shared),
                         ["sitl_a", "in use by another loom_sim run"])
        r.expect_refusal("output", "a second sitl on a live --frames-socket",
                         ["sitl", "--autopilot", "px4", "--scenario", scn, "--out", w + "/sitl_b", "--no-flight-binary",
                          "--frames-socket", sock, "--link-port", "14602", "--timeout-s", "1"],
                         ["--frames-socket", "served by another process"])
    else:
        for name in ("a second run on an --out in use", "a second sitl on a live --frames-socket"):
            r.record("output", name, "silent", "the first sitl did not come up")
    first.send_signal(signal.SIGTERM)
    try:
        first.wait(timeout=20)
    except subprocess.TimeoutExpired:
        first.kill()
    stale = w + "/stale.sock"
    s = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
    s.bind(stale)
    s.close()  # bound, never served: a crashed run's leftover
    # It runs (no loom_flight: the flight ends at its timeout, RESULT: failure, exit 1).
    rc, out, err = r.run(["sitl", "--autopilot", "px4", "--scenario", scn, "--out", w + "/sitl_c", "--no-flight-binary",
                          "--frames-socket", stale, "--link-port", "14603", "--timeout-s", "0.5"])
    verdict = r.classify(rc, err) or ("ok" if "RESULT:" in out and "--frames-socket" not in err else "silent")
    r.record("valid", "sitl over a stale --frames-socket", verdict, (err.strip().splitlines() or [""])[-1][:150])


def shard_cases(r):
    """--shard and loom_sim merge (docs/closed-loop.md, "Sharding and merging"): bad shard specs, a shard into a
    used folder, and merges of sets that are not one run's or whose files were damaged, FIFOs among them."""
    w = r.work
    base = ["fault-campaign", "--injections", "1", "--seed", "1", "--jobs", "1"]
    for spec, why in (("0/2", "K must be 1 to N"), ("3/2", "K must be 1 to N"), ("x", "not K/N"), ("2/0", "N must be")):
        r.expect_refusal("shard", "fault-campaign --shard %s" % spec, base + ["--out", w + "/s_bad", "--shard", spec],
                         ["--shard " + spec, why])
    shards = [w + "/s1", w + "/s2"]
    for k, d in enumerate(shards, 1):
        r.expect_accept("shard", "fault-campaign --shard %d/2" % k, base + ["--out", d, "--shard", "%d/2" % k])
    r.expect_refusal("shard", "a shard into a used folder", base + ["--out", shards[0], "--shard", "1/2"],
                     [shards[0], "is not empty"])
    out = w + "/s_merged"
    r.expect_accept("shard", "merge of both shards", ["merge", "--out", w + "/s_good"] + shards,
                    check=lambda text: "result=pass" in text)
    r.expect_refusal("shard", "merge with a shard missing", ["merge", "--out", out, shards[0]], ["2/2", "missing"])
    r.expect_refusal("shard", "merge with a shard twice", ["merge", "--out", out] + shards + [shards[1]],
                     ["both shard 2/2"])
    r.expect_refusal("shard", "merge into a shard's folder", ["merge", "--out", shards[0] + "/m"] + shards,
                     ["inside"])
    r.expect_refusal("shard", "merge of a folder that is no shard", ["merge", "--out", out, shards[0], w],
                     ["has no shard.manifest"])

    def damaged(name, change):
        d = w + "/s_" + name
        shutil.copytree(shards[1], d)
        change(d)
        return d

    def cut(d):
        with open(d + "/injections.csv", "r+b") as f:
            f.truncate(os.path.getsize(d + "/injections.csv") - 5)

    def garble_manifest(d):
        with open(d + "/shard.manifest", "r+b") as f:
            f.seek(30)
            f.write(b"\x00\xff")

    def fifo_manifest(d):
        os.unlink(d + "/shard.manifest")
        fifo(d + "/shard.manifest")

    for name, change, must in (("cut", cut, ["injections.csv", "truncated"]),
                               ("garbled", garble_manifest, ["shard.manifest", "damaged"]),
                               ("fifo_manifest", fifo_manifest, ["shard.manifest", "not a regular file (a FIFO)"]),
                               ("fifo_file", lambda d: fifo(d + "/extra.csv"), ["extra.csv", "not a regular file"])):
        r.expect_refusal("shard", "merge of a shard %s" % name.replace("_", " "),
                         ["merge", "--out", out, shards[0], damaged(name, change)], must)
    if os.path.exists(out):
        r.record("shard", "merge refused: nothing written", "silent", out + " exists")


def more_options(r, good, scn):
    """Repeated and conflicting options, hexadecimal numbers, unknown textures, messages in the user's terms."""
    w = r.work
    r.expect_refusal("option", "fly --out A --out B", ["fly", "--scenario", scn, "--out", w + "/A", "--out", w + "/B"],
                     "--out given twice")
    r.expect_refusal("option", "replay --fps 30 --fps 31", replay_args(good, w + "/o30", "--fps", "30", "--fps", "31"),
                     "--fps given twice")
    r.expect_refusal("option", "encounters --truth-tracks --interim-track-adapter",
                     ["encounters", "--n", "1", "--out", w + "/e1", "--truth-tracks", "--interim-track-adapter"],
                     ["--truth-tracks", "--interim-track-adapter", "cannot be given together"])
    r.expect_refusal("option", "replay --interval-s with --interval-frames",
                     replay_args(good, w + "/o31", "--interval-s", "0.1", "--interval-frames", "2"),
                     ["--interval-s", "--interval-frames", "cannot be given together"])
    r.expect_refusal("option", "sitl --no-flight-binary --flight-binary X",
                     ["sitl", "--autopilot", "px4", "--scenario", scn, "--no-flight-binary", "--flight-binary", "x"],
                     ["--no-flight-binary", "--flight-binary"])
    r.expect_refusal("option", "sitl --autopilot bogus", ["sitl", "--autopilot", "bogus", "--scenario", scn],
                     "--autopilot bogus: not px4 or ardupilot")
    r.expect_refusal("number", "fly --fault camera_stall@0x4", ["fly", "--scenario", scn, "--out", w + "/o32",
                                                               "--fault", "camera_stall@0x4"], "camera_stall@0x4")
    r.expect_refusal("number", "replay --fps ' 30'", replay_args(good, w + "/o33", "--fps", " 30"), "--fps")
    stamps = os.path.join(w, "stamps_hex")
    shutil.copytree(good, stamps)
    with open(os.path.join(stamps, "timestamps.txt"), "w") as f:
        f.write("".join("%f\n" % (0.1 * n) for n in range(FRAMES - 1)) + "0x1p-3\n")
    r.expect_refusal("number", "timestamps.txt with 0x1p-3", replay_args(stamps, w + "/o34"),
                     ["timestamps.txt", "0x1p-3", "not a decimal number"])
    r.expect_refusal("option", "approach --texture foo", ["approach", "--out", w + "/t1", "--motion", "static",
                                                         "--duration", "0.1", "--texture", "foo"],
                     ["--texture 'foo'", "graf1"])
    r.expect_refusal("option", "approach --texture ../textures/graf1",
                     ["approach", "--out", w + "/t2", "--motion", "static", "--duration", "0.1", "--texture",
                      "../textures/graf1"], "--texture '../textures/graf1'")
    r.expect_refusal("option", "approach --end beyond --start", ["approach", "--out", w + "/t3", "--start", "6",
                                                                "--end", "7"], ["--end", "--start"])
    r.expect_refusal("option", "intruders --frames-per-sequence 30000",
                     ["intruders", "--out", w + "/i2", "--frames-per-sequence", "30000"], ["--frames-per-sequence", "20000"])
    # tracks.csv frame -5: refused with the file and the line, not scored.
    rec = os.path.join(w, "scored")
    shutil.copytree(good, rec)
    with open(os.path.join(rec, "truth.csv"), "w") as f:
        f.write("frame,x,y,w,h,id\n1,0,0,10,10,1\n")
    out = os.path.join(w, "scored_out")
    os.makedirs(out)
    with open(os.path.join(out, "tracks.csv"), "w") as f:
        f.write("frame,track_id,x,y,w,h,state\n1,1,0,0,10,10,confirmed\n-5,2,0,0,10,10,confirmed\n")
    r.expect_refusal("number", "tracks.csv row at frame -5",
                     ["motion-eval", "--recording", rec, "--out", out, "--score-only"], ["tracks.csv:3:", "'-5'"])
    r.expect_refusal("option", "motion-eval --score-only --fps 10",
                     ["motion-eval", "--recording", rec, "--out", out, "--score-only", "--fps", "10"],
                     ["--score-only", "--fps"])


def flight_cases(r, good):
    """loom_flight: the configuration file, commands_csv, the stream camera, repeated options, the mission."""
    w = r.work
    replay = ["--mode", "replay", "--camera", "frames:" + good, "--width", str(W), "--height", str(H)]
    r.expect_refusal("hang", "loom_flight --config FIFO", ["--config", fifo(w + "/flight.conf")],
                     ["flight.conf", "not a regular file (a FIFO)"], flight=True)
    r.expect_refusal("hang", "loom_flight --config /dev/zero", ["--config", "/dev/zero"],
                     ["/dev/zero", "not a regular file (a device)"], flight=True)
    r.expect_refusal("hang", "loom_flight commands_csv FIFO", replay + ["--commands_csv", fifo(w + "/cmd/commands.csv")],
                     ["commands_csv", "not a regular file (a FIFO)"], flight=True)
    r.expect_refusal("output", "loom_flight commands_csv in a missing folder, refused before the replay",
                     replay + ["--commands_csv", w + "/no/such/folder/commands.csv"], ["commands_csv", "No such file"],
                     flight=True, check=lambda rc, out, err: "shutdown:" not in out)
    r.expect_refusal("output", "loom_flight commands_csv on a full disk (file size limit)",
                     replay + ["--commands_csv", w + "/cmd_full.csv"], ["commands_csv", "File too large"], flight=True,
                     limit_size=True)
    plain = w + "/plain.sock"
    open(plain, "w").close()
    r.expect_refusal("camera", "loom_flight --camera stream: of a regular file",
                     ["--camera", "stream:" + plain, "--link", "udp://127.0.0.1:9"], ["plain.sock", "not a socket"],
                     flight=True)
    nobody = w + "/nobody.sock"
    s = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
    s.bind(nobody)
    s.close()
    r.expect_refusal("camera", "loom_flight --camera stream: nobody serves",
                     ["--camera", "stream:" + nobody, "--link", "udp://127.0.0.1:9", "--camera_timeout_s", "1"],
                     ["nobody serves the socket", "camera_timeout_s", "connection refused"], flight=True)
    r.expect_refusal("option", "loom_flight --fps 30 --fps 31", ["--fps", "30", "--fps", "31"], "--fps given twice",
                     flight=True)
    conf = w + "/a.conf"
    with open(conf, "w") as f:
        f.write("fps = 30\n")
    r.expect_refusal("option", "loom_flight --config a --config b", ["--config", conf, "--config", conf],
                     "--config given twice", flight=True)
    r.expect_refusal("option", "loom_flight --self-test --mode fly", ["--self-test", "--mode", "fly"],
                     ["--self-test", "--mode"], flight=True)
    r.expect_refusal("number", "loom_flight --fps 0x1e", ["--fps", "0x1e"], "fps", flight=True)
    r.expect_refusal("number", "loom_flight mission waypoint 1 km below the origin",
                     ["--mode", "fly", "--mission", "5,0,-1.5;10,0,1000"], ["waypoint 2", "below the local origin"],
                     flight=True)
    r.expect_refusal("number", "loom_flight 24x24 frames (the detector's region of interest)",
                     ["--mode", "replay", "--camera", "frames:" + os.path.join(w, "tiny"), "--width", "24", "--height", "24"],
                     ["region of interest", "16x16 px"], flight=True)
    wide = ";".join("%d.123456789012,-1.12345678901,-1.5" % (n + 1) for n in range(64))
    r.expect_refusal("valid", "loom_flight a mission of 64 waypoints passes the configuration (no link to fly it)",
                     ["--mode", "fly", "--mission", wide, "--camera", "stream:" + nobody, "--camera_timeout_s", "0.2",
                      "--link", "udp://127.0.0.1:9"], "nobody serves the socket", flight=True,
                     check=lambda rc, out, err: rc == 3 and ("mission = " + wide) in out)
    r.expect_accept("valid", "loom_flight a plain replay", replay, flight=True,
                    check=lambda out: "frames_captured=%d " % FRAMES in out)


def mutations(r, count, seed):
    rng = random.Random(seed)
    w = r.work
    base = write_recording(os.path.join(w, "mut_base"))
    with open(os.path.join(base, "timestamps.txt"), "w") as f:
        f.write("".join("%.6f\n" % (n / 30.0) for n in range(FRAMES)))
    with open(os.path.join(base, "labels.txt"), "w") as f:
        f.write("".join("%d\n" % (n % 2) for n in range(FRAMES)))
    files = sorted(os.listdir(base))
    for i in range(count):
        folder = os.path.join(w, "mut_%03d" % i)
        shutil.copytree(base, folder)
        victim = rng.choice(files)
        path = os.path.join(folder, victim)
        data = bytearray(open(path, "rb").read())
        op = rng.choice(("flip", "cut", "insert", "header"))
        if op == "flip" and data:
            for _ in range(rng.randint(1, 4)):
                data[rng.randrange(len(data))] = rng.randrange(256)
        elif op == "cut" and data:
            del data[rng.randrange(len(data)):]
        elif op == "insert":
            at = rng.randrange(len(data) + 1)
            data[at:at] = bytes(rng.randrange(256) for _ in range(rng.randint(1, 8)))
        else:  # the first 16 bytes, where the header or the first lines are
            for _ in range(rng.randint(1, 3)):
                data[rng.randrange(min(16, len(data)))] = rng.randrange(256)
        open(path, "wb").write(bytes(data))
        out = os.path.join(w, "mut_out_%03d" % i)
        rc, stdout, err = r.run(replay_args(folder, out))
        verdict = r.classify(rc, err)
        name = "%s of %s" % (op, victim)
        if verdict is None:
            if rc == 0:
                # Accepted: then every frame must be in detections.csv (a flip
                # in the pixels is a valid frame), and nothing refused.
                try:
                    rows = sum(1 for _ in open(os.path.join(out, "detections.csv"))) - 1
                except OSError:
                    rows = -1
                verdict = "ok" if rows == FRAMES and "refused" not in err else "silent"
                detail = "accepted, %d rows" % rows
            else:
                named = victim in err or any(f in err for f in files)
                verdict = "ok" if err.strip() and named else "silent"
                detail = (err.strip().splitlines() or [""])[0][:150]
        else:
            detail = ""
        r.record("mutation", name, verdict, detail)
        if r.loom_flight is not None:
            r.record("mutation", name + " (loom_flight)", *flight_mutation(r, folder, files, victim))
        shutil.rmtree(folder, ignore_errors=True)
        shutil.rmtree(out, ignore_errors=True)


def flight_mutation(r, folder, files, victim):
    """The same mutated recording through loom_flight --mode replay: refused at start-up naming a file of the
    recording, or replayed with every frame accounted for (captured, or a counted camera error)."""
    rc, out, err = r.run(["--mode", "replay", "--camera", "frames:" + folder, "--width", str(W), "--height", str(H)],
                         flight=True)
    verdict = r.classify(rc, err)
    if verdict is not None:
        return verdict, ""
    if rc == 0:
        m = re.search(r"frames_captured=(\d+) .*camera_errors=(\d+)", out)
        accounted = m is not None and int(m.group(1)) + int(m.group(2)) == FRAMES
        return ("ok" if accounted else "silent"), (m.group(0)[:80] if m else "no counters line")
    named = victim in err or any(f in err for f in files)
    return ("ok" if err.strip() and named else "silent"), (err.strip().splitlines() or [""])[-1][:150]


def main():
    if len(sys.argv) < 2:
        print(__doc__)
        return 2
    loom_sim = os.path.abspath(sys.argv[1])
    rest = sys.argv[2:]
    loom_flight = None
    if rest and not rest[0].startswith("--"):
        loom_flight = os.path.abspath(rest[0])
        rest = rest[1:]
    opts = {"--mutations": 300, "--seed": 1, "--timeout": 30}
    it = iter(rest)
    for a in it:
        if a not in opts:
            print("bad_inputs.py: unknown option %s (takes %s)" % (a, ", ".join(opts)), file=sys.stderr)
            return 2
        opts[a] = int(next(it))
    work = tempfile.mkdtemp(prefix="loom_bad_inputs_")
    r = Runner(loom_sim, loom_flight, opts["--timeout"], work)
    try:
        hand_made(r)
        shard_cases(r)
        if loom_flight is not None:
            flight_cases(r, os.path.join(work, "good"))
        else:
            print("bad_inputs: no LOOM_FLIGHT given: its cases are left out")
        mutations(r, opts["--mutations"], opts["--seed"])
    finally:
        for root, dirs, _ in os.walk(work):
            for d in dirs:
                os.chmod(os.path.join(root, d), 0o755)
        shutil.rmtree(work, ignore_errors=True)
    kinds = []
    for kind, *_ in r.rows:
        if kind not in kinds:
            kinds.append(kind)
    print("%-10s %6s %6s %6s %6s %6s %7s" % ("kind", "cases", "ok", "hang", "crash", "silent", "unclear"))
    totals = {"ok": 0, "hang": 0, "crash": 0, "silent": 0, "unclear": 0}
    for kind in kinds:
        rows = [row for row in r.rows if row[0] == kind]
        counts = {v: sum(1 for row in rows if row[2] == v) for v in totals}
        for v in totals:
            totals[v] += counts[v]
        print("%-10s %6d %6d %6d %6d %6d %7d" % (kind, len(rows), counts["ok"], counts["hang"], counts["crash"],
                                                 counts["silent"], counts["unclear"]))
    print("%-10s %6d %6d %6d %6d %6d %7d" % ("all", len(r.rows), totals["ok"], totals["hang"], totals["crash"],
                                             totals["silent"], totals["unclear"]))
    bad = [row for row in r.rows if row[2] != "ok"]
    for kind, name, verdict, detail in bad:
        print("  %s: %s [%s] %s" % (verdict.upper(), name, kind, detail))
    print("bad_inputs: %s" % ("every case answered as documented" if not bad else "%d cases not" % len(bad)))
    return 0 if not bad else 1


if __name__ == "__main__":
    sys.exit(main())
