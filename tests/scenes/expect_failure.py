#!/usr/bin/python3
"""Runs a command that must fail: checks its exit code and that its output contains a text.

  expect_failure.py CODE 'expected text' -- command args...
"""
import subprocess
import sys

code, text = int(sys.argv[1]), sys.argv[2]
cmd = sys.argv[sys.argv.index("--") + 1:]
p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
out = p.stdout
print(out)
if p.returncode != code:
    sys.exit("FAIL: exit code %d, expected %d" % (p.returncode, code))
if text not in out:
    sys.exit("FAIL: output lacks the text: %s" % text)
print("PASS")
