#!/usr/bin/env python3
"""Bad inputs against loom_sim, as a new user would hand them over.

Hand-made cases (each kind of defect the hardening covers: damaged frames,
FIFOs, unwritable outputs, overflowing numbers, bad options, messages) and
mutated recordings (bytes flipped, cut, inserted at random in a small
valid recording, from a seed). Every case runs with a time limit and is
classed:

  hang     the time limit ran out
  crash    killed by a signal (or a sanitizer's report on stderr)
  silent   a refusal expected, but exit status 0 or nothing on stderr;
           or exit 0 with a result that does not account for every frame
  ok       the documented answer: refused with a message naming the
           file / option / key, or accepted (a valid but unusual input)

Usage: bad_inputs.py LOOM_SIM [--mutations N] [--seed S] [--timeout S]
Exit status 0 only when every case is ok. docs/data-formats.md and
README.md ("Every command checks its whole command line") say what each
answer should be.
"""
import os
import random
import shutil
import signal
import stat
import subprocess
import sys
import tempfile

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


class Runner:
    def __init__(self, loom_sim, timeout_s, work):
        self.loom_sim, self.timeout_s, self.work = loom_sim, timeout_s, work
        self.rows = []  # (kind, name, verdict, detail)

    def run(self, args):
        try:
            p = subprocess.run([self.loom_sim] + args, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                               timeout=self.timeout_s, cwd=self.work)
            return p.returncode, p.stdout.decode(errors="replace"), p.stderr.decode(errors="replace")
        except subprocess.TimeoutExpired:
            return None, "", ""

    def record(self, kind, name, verdict, detail=""):
        self.rows.append((kind, name, verdict, detail))

    def classify(self, rc, err):
        if rc is None:
            return "hang"
        if rc < 0 or "AddressSanitizer" in err or "runtime error:" in err:
            return "crash"
        return None

    def expect_refusal(self, kind, name, args, must_name=None):
        """Refused: non-zero status and a message (naming `must_name` if given)."""
        rc, out, err = self.run(args)
        verdict = self.classify(rc, err)
        if verdict is None:
            if rc == 0 or not err.strip():
                verdict = "silent"
            elif must_name is not None and must_name not in err:
                verdict = "silent"
            else:
                verdict = "ok"
        self.record(kind, name, verdict, (err.strip().splitlines() or [""])[-1][:150] if verdict != "hang" else "")

    def expect_accept(self, kind, name, args, check=None):
        """Accepted: exit 0, and `check(out_text)` (when given) holds."""
        rc, out, err = self.run(args)
        verdict = self.classify(rc, err)
        if verdict is None:
            verdict = "ok" if rc == 0 and (check is None or check(out)) else "silent"
        self.record(kind, name, verdict, (err.strip().splitlines() or out.strip().splitlines() or [""])[-1][:150])


def replay_args(rec, out, *extra):
    return ["replay", "--recording", rec, "--out", out, "--no-pictures"] + list(extra)


def scenario_text(**changes):
    lines = {
        "scenario": "scenario straight", "name": "name bad", "environment": "environment indoor",
        "camera": "camera width=160 height=120 fps=30 fov_deg=92",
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
                     replay_args(write_recording(os.path.join(w, "tiny"), 4, 24, 24), w + "/o12"))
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
        r.expect_refusal("output", "detections.csv on a full disk", replay_args(good, out_full), "detections.csv")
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

    # Numbers from the user.
    def scenario_case(name, must_name, **changes):
        path = os.path.join(w, "scn_%d.scn" % len(r.rows))
        with open(path, "w") as f:
            f.write(scenario_text(**changes))
        r.expect_refusal("number", name, ["fly", "--scenario", path, "--out", w + "/fly_%d" % len(r.rows)], must_name)

    scenario_case("scenario timeout_s 7.2e7", "timeout_s", timeout_s="timeout_s 7.2e7")
    scenario_case("scenario fps=1e-300", "fps", camera="camera width=160 height=120 fps=1e-300 fov_deg=92")
    scenario_case("scenario fps=nan", "fps", camera="camera width=160 height=120 fps=nan fov_deg=92")
    scenario_case("scenario width=1e12", "width", camera="camera width=1e12 height=120 fps=30 fov_deg=92")
    scenario_case("scenario fov_deg=180", "fov_deg", camera="camera width=160 height=120 fps=30 fov_deg=180")
    scenario_case("scenario blur_samples=65", "blur_samples", sensor="sensor noise_sigma=2 blur_samples=65 exposure_s=0.01")
    scenario_case("scenario altitude above the ceiling", "altitude", start="start x=0 y=0 altitude=3.6 yaw_deg=0")
    scenario_case("scenario unknown key", "spede", speed="spede cruise_mps=2")
    r.expect_refusal("number", "replay --fps 1e-300", replay_args(good, w + "/o17", "--fps", "1e-300"), "--fps")
    r.expect_refusal("number", "replay --fps inf", replay_args(good, w + "/o18", "--fps", "inf"), "--fps")

    # Options.
    r.expect_refusal("option", "--fps abc", replay_args(good, w + "/o19", "--fps", "abc"), "--fps")
    r.expect_refusal("option", "--fps without a value", replay_args(good, w + "/o20", "--fps"), "--fps")
    r.expect_refusal("option", "intruders --width abc", ["intruders", "--out", w + "/i1", "--width", "abc"], "--width")
    r.expect_refusal("option", "unknown --fsp 10", replay_args(good, w + "/o21", "--fsp", "10"), "--fps")
    r.expect_refusal("option", "unknown --no-picture", replay_args(good, w + "/o22", "--no-picture"), "--no-pictures")
    r.expect_refusal("option", "--ratio 5", replay_args(good, w + "/o23", "--ratio", "5"), "--ratio")
    r.expect_refusal("option", "--camera-fov-deg 500", replay_args(good, w + "/o24", "--camera-fov-deg", "500"),
                     "--camera-fov-deg")
    r.expect_refusal("option", "bench --frames -5", ["bench", "--frames", "-5"], "--frames")
    r.expect_refusal("option", "campaign --print-flight 1e12",
                     ["campaign", "--flights", "2", "--seed", "1", "--out", w + "/c1", "--print-flight", "1e12"],
                     "--print-flight")
    r.expect_refusal("option", "campaign --flights 1.9", ["campaign", "--flights", "1.9", "--seed", "1", "--out", w + "/c2"],
                     "--flights")
    r.expect_refusal("option", "an unknown command", ["replai"], "replay")

    # Valid but unusual: accepted.
    r.expect_accept("valid", "a plain replay", replay_args(good, w + "/o25"))
    r.expect_accept("valid", "--help", ["--help"])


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
        shutil.rmtree(folder, ignore_errors=True)
        shutil.rmtree(out, ignore_errors=True)


def main():
    if len(sys.argv) < 2:
        print(__doc__)
        return 2
    loom_sim = os.path.abspath(sys.argv[1])
    opts = {"--mutations": 300, "--seed": 1, "--timeout": 30}
    it = iter(sys.argv[2:])
    for a in it:
        if a not in opts:
            print("bad_inputs.py: unknown option %s (takes %s)" % (a, ", ".join(opts)), file=sys.stderr)
            return 2
        opts[a] = int(next(it))
    work = tempfile.mkdtemp(prefix="loom_bad_inputs_")
    r = Runner(loom_sim, opts["--timeout"], work)
    try:
        hand_made(r)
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
    print("%-10s %6s %6s %6s %6s %6s" % ("kind", "cases", "ok", "hang", "crash", "silent"))
    totals = {"ok": 0, "hang": 0, "crash": 0, "silent": 0}
    for kind in kinds:
        rows = [row for row in r.rows if row[0] == kind]
        counts = {v: sum(1 for row in rows if row[2] == v) for v in totals}
        for v in totals:
            totals[v] += counts[v]
        print("%-10s %6d %6d %6d %6d %6d" % (kind, len(rows), counts["ok"], counts["hang"], counts["crash"], counts["silent"]))
    print("%-10s %6d %6d %6d %6d %6d" % ("all", len(r.rows), totals["ok"], totals["hang"], totals["crash"], totals["silent"]))
    bad = [row for row in r.rows if row[2] != "ok"]
    for kind, name, verdict, detail in bad:
        print("  %s: %s [%s] %s" % (verdict.upper(), name, kind, detail))
    print("bad_inputs: %s" % ("every case answered as documented" if not bad else "%d cases not" % len(bad)))
    return 0 if not bad else 1


if __name__ == "__main__":
    sys.exit(main())
