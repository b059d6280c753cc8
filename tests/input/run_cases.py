#!/usr/bin/python3
"""The input test corpus (ctest label "input"): runs caisson-sim on the cases of cases.txt.

  run_cases.py CASES --list
      one line per case: its name, and "run" if it needs the fixture run (ctest registration)
  run_cases.py CASES --make-run --sim BIN --data DIR --run DIR
      the fixture: a small caisson run to 1 m with two checkpoints, for the restart cases
  run_cases.py CASES --case NAME --sim BIN --scenes DIR --data DIR --work DIR --run DIR
      runs one case (--all: every case, one after the other)

A case is one line of CASES (fields separated by "|", which no field may hold):

  name | exit code | message fragment | arguments | directives

The arguments are split as a shell would (quotes, no expansion) and the program runs with the
case's own empty work folder as its current directory.  Placeholders, in the arguments and the
directives: {scenes} (apps/scenes), {data} (tests/input/data), {work} (the case's folder),
{run} (the fixture run), {ckpt} (the fixture's first checkpoint), {first} (its file name).
Directives, separated by " && ", prepare the case before the run:
  write PATH TEXT     a text file            mkdir PATH         a folder
  copy SRC DST        a file or a folder     corrupt PATH       64 KiB of random bytes in the
  truncate PATH N     keep the first N bytes                    middle of the file (seeded)
  damage PATH DATASET one byte of the values of an HDF5 dataset changed (h5py finds them)
and check it after the run:
  present PATH        the file exists (a .png only if the plot interpreter has matplotlib)
  absent PATH         it does not exist      nowhere NAME       no file NAME anywhere under
                                                                {work}
The case passes when the exit code is the expected one, the output (stdout and stderr) holds
the fragment ("-": no fragment), every check holds, and a refused input (exit code 2) has
written nothing: every file under {work} is as the directives left it."""
import argparse
import os
import random
import shlex
import shutil
import subprocess
import sys

PLOT_PYTHON = os.environ.get("CAISSON_SIM_PYTHON", "/usr/bin/python3")


def read_cases(path):
    cases = []
    with open(path) as f:
        for number, raw in enumerate(f, 1):
            line = raw.strip()
            if not line or line.startswith("#"):
                continue
            fields = [x.strip() for x in line.split("|")]
            if len(fields) not in (4, 5):
                sys.exit("%s:%d: expected 'name | exit | fragment | arguments [| directives]'"
                         % (path, number))
            name, code, fragment, args = fields[:4]
            directives = [d.strip() for d in fields[4].split(" && ")] if len(fields) == 5 else []
            if any(c["name"] == name for c in cases):
                sys.exit("%s:%d: case '%s' is defined twice" % (path, number, name))
            cases.append({"name": name, "code": int(code), "fragment": fragment, "args": args,
                          "directives": directives, "line": number})
    return cases


def needs_run(case):
    text = case["args"] + " ".join(case["directives"])
    return any(p in text for p in ("{run}", "{ckpt}", "{first}"))


def fixture_checkpoints(run):
    d = os.path.join(run, "checkpoints")
    return sorted(f for f in os.listdir(d) if f.startswith("step_") and f.endswith(".h5"))


def substitute(text, places):
    for key, value in places.items():
        text = text.replace("{%s}" % key, value)
    return text


def snapshot(folder):
    """Every file and folder under `folder` with its size and modification time."""
    state = {}
    for root, dirs, files in os.walk(folder):
        for name in dirs + files:
            p = os.path.join(root, name)
            st = os.lstat(p)
            state[os.path.relpath(p, folder)] = (st.st_size, st.st_mtime_ns)
    return state


def has_matplotlib():
    try:
        return subprocess.call([PLOT_PYTHON, "-c", "import matplotlib"],
                               stderr=subprocess.DEVNULL) == 0
    except OSError:
        return False


def prepare(directive, work):
    words = shlex.split(directive)
    verb, rest = words[0], words[1:]
    if verb == "write":
        os.makedirs(os.path.dirname(os.path.abspath(rest[0])), exist_ok=True)
        with open(rest[0], "w") as f:
            f.write(" ".join(rest[1:]) + "\n")
    elif verb == "mkdir":
        os.makedirs(rest[0], exist_ok=True)
    elif verb == "copy":
        if os.path.isdir(rest[0]):
            shutil.copytree(rest[0], rest[1])
        else:
            os.makedirs(os.path.dirname(os.path.abspath(rest[1])), exist_ok=True)
            shutil.copyfile(rest[0], rest[1])
    elif verb == "corrupt":
        size = os.path.getsize(rest[0])
        block = min(65536, size // 2)
        rng = random.Random(16)
        with open(rest[0], "r+b") as f:
            f.seek(size // 2 - block // 2)
            f.write(bytes(rng.getrandbits(8) for _ in range(block)))
    elif verb == "damage":
        import h5py  # only here: the place of a dataset's values in the file
        with h5py.File(rest[0], "r") as f:
            offset = f[rest[1]].id.get_offset()
        with open(rest[0], "r+b") as f:
            f.seek(offset + 8)
            byte = f.read(1)
            f.seek(offset + 8)
            f.write(bytes([byte[0] ^ 0x5A]))
    elif verb == "truncate":
        with open(rest[0], "r+b") as f:
            f.truncate(int(rest[1]))
    else:
        return False
    return True


def check(directive, work, output):
    words = shlex.split(directive)
    verb, rest = words[0], words[1:]
    if verb == "present":
        if rest[0].endswith(".png") and not has_matplotlib():
            print("(no matplotlib for %s: %s not checked)" % (PLOT_PYTHON, rest[0]))
            return None
        return None if os.path.exists(rest[0]) else "%s does not exist" % rest[0]
    if verb == "absent":
        return "%s exists" % rest[0] if os.path.lexists(rest[0]) else None
    if verb == "nowhere":
        for root, dirs, files in os.walk(work):
            if rest[0] in dirs + files:
                return "%s was created in %s" % (rest[0], root)
        return None
    return "unknown directive '%s'" % directive


def run_case(case, opts):
    work = os.path.abspath(os.path.join(opts.work))
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    places = {"scenes": opts.scenes, "data": opts.data, "work": work, "run": opts.run or ""}
    if needs_run(case):
        first = fixture_checkpoints(opts.run)[0]
        places["first"] = first
        places["ckpt"] = os.path.join(opts.run, "checkpoints", first)
    checks = []
    for d in case["directives"]:
        d = substitute(d, places)
        if not prepare(d, work):
            checks.append(d)
    before = snapshot(work)
    args = [substitute(a, places) for a in shlex.split(case["args"])]
    cmd = [opts.sim] + args
    print("case %s (cases.txt line %d): %s" % (case["name"], case["line"], shlex.join(cmd)))
    p = subprocess.run(cmd, cwd=work, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                       timeout=600)
    print(p.stdout)
    fails = []
    if p.returncode != case["code"]:
        fails.append("exit code %d, expected %d" % (p.returncode, case["code"]))
    fragment = substitute(case["fragment"], places)
    if fragment != "-" and fragment not in p.stdout:
        fails.append("the output lacks: %s" % fragment)
    if case["code"] == 2:
        after = snapshot(work)
        changed = sorted(k for k in set(before) | set(after) if before.get(k) != after.get(k))
        if changed:
            fails.append("a refused input wrote into %s: %s" % (work, ", ".join(changed[:5])))
    for d in checks:
        problem = check(d, work, p.stdout)
        if problem:
            fails.append(problem)
    if fails:
        print("FAIL: " + "; ".join(fails))
        return False
    print("PASS")
    return True


def make_run(opts):
    shutil.rmtree(opts.run, ignore_errors=True)
    cmd = [opts.sim, os.path.join(opts.data, "caisson_small.prm"), "--output", opts.run]
    print(shlex.join(cmd))
    rc = subprocess.call(cmd)
    if rc != 0:
        sys.exit("FAIL: the fixture run exited with %d" % rc)
    if len(fixture_checkpoints(opts.run)) < 2:
        sys.exit("FAIL: the fixture run wrote fewer than two checkpoints")
    print("PASS")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("cases")
    ap.add_argument("--list", action="store_true")
    ap.add_argument("--make-run", action="store_true")
    ap.add_argument("--case")
    ap.add_argument("--all", action="store_true")
    ap.add_argument("--sim")
    ap.add_argument("--scenes")
    ap.add_argument("--data")
    ap.add_argument("--work")
    ap.add_argument("--run")
    opts = ap.parse_args()
    cases = read_cases(opts.cases)
    if opts.list:
        for c in cases:
            print(c["name"] + (" run" if needs_run(c) else ""))
        return
    if opts.make_run:
        return make_run(opts)
    selected = cases if opts.all else [c for c in cases if c["name"] == opts.case]
    if not selected:
        sys.exit("no case '%s' in %s" % (opts.case, opts.cases))
    base = opts.work
    ok = True
    for c in selected:
        opts.work = os.path.join(base, c["name"]) if opts.all else base
        ok = run_case(c, opts) and ok
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
