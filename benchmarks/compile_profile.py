"""Where a cold compile of ``blister ensemble default`` goes, per kernel (numba's compile
events; exclusive times: a kernel's own, its callees' taken off). Run in a fresh process
with fresh caches: ``python benchmarks/compile_profile.py`` prints JSON as its last line."""
import json
import os
import tempfile
import time

os.environ["BLISTERCLI_CACHE_DIR"] = tempfile.mkdtemp(prefix="blistercli-cold-")
for var in ("BLISTERCLI_NUMBA_CACHE_DIR", "NUMBA_CACHE_DIR"):
    os.environ.pop(var, None)

from numba.core import event  # noqa: E402

times, stack = {}, []


class _Listener(event.Listener):
    def on_start(self, ev):
        stack.append((ev.data["dispatcher"].py_func.__name__, time.perf_counter()))

    def on_end(self, ev):
        name, started = stack.pop()
        took = time.perf_counter() - started
        times[name] = times.get(name, 0.0) + took
        if stack:                                  # exclusive: not the caller's own time
            times[stack[-1][0]] = times.get(stack[-1][0], 0.0) - took


event.register("numba:compile", _Listener())
from blistercli.commands.main import main  # noqa: E402

t = time.perf_counter()
code = main(["-q", "ensemble", "default", "--out", tempfile.mkdtemp(), "--n-jobs", "1"])
print(json.dumps({"run_s": time.perf_counter() - t, "exit": code, "kernels": times}))   # the last line
