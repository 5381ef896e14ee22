#!/usr/bin/env python3
"""cramq_log: log a robot episode from Python through the C API (include/cramq/log/cramq_log.h).

The example for Python executors. It needs only the shared library libcramq_log_c.so (built as the
CMake target cramq_log_c, installed to <prefix>/lib); no C++ compiler, no extension module.

    from cramq_log import Writer
    with Writer("episode.cramlog", metadata={"name": "demo"}) as w:
        goal = w.compound("Achieve", w.compound("ObjectInHand", w.atom("Cup1")))
        task = w.new_task_id()
        w.task_begin(task, 0, "achieve", goal)           # t: now, by the writer's monotonic clock
        w.pose("Robot", w.stamp(1718000000, 5), (1.0, 2.0, 0.0), (1.0, 0.0, 0.0, 0.0))  # a ROS stamp
        w.task_end(task, "Done")

Times are int nanoseconds since the episode start. An event's `t` defaults to now (the writer's
monotonic clock, started when the writer opened); `w.stamp(sec, nanosec)` converts a ROS-style
stamp (counted from the episode's wall-clock start, or from `w.set_stamp_origin(sec, nanosec)` for
simulated time), `w.unix_time(ns)` a system-clock time.

Run as a script it logs a small episode: python3 cramq_log.py [--lib PATH] OUT.cramlog
"""
import argparse
import ctypes
import ctypes.util
import json
import os
import sys

_STATUSES = {"Created": 1, "Active": 2, "Done": 3, "Failed": 4, "Evaporated": 5}
_DESIGNATOR_TYPES = {"object": 1, "location": 2, "action": 3}
u32, u64, i64, dbl = ctypes.c_uint32, ctypes.c_uint64, ctypes.c_int64, ctypes.c_double


class CramqLogError(RuntimeError):
    pass


# Where `cmake --install` put libcramq_log_c, relative to this file's folder; the installed copy of this
# module has it filled in (cmake/CramqInstall.cmake), the source copy does not.
_LIBDIR_FROM_MODULE = "@CRAMQ_PYTHON_TO_LIBDIR@"


def _installed_library():
    if _LIBDIR_FROM_MODULE.startswith("@"):
        return None
    here = os.path.dirname(os.path.abspath(__file__))
    candidate = os.path.normpath(os.path.join(here, _LIBDIR_FROM_MODULE, "libcramq_log_c.so.0"))
    return candidate if os.path.exists(candidate) else None


def load_library(path=None):
    """Loads libcramq_log_c: `path`, else $CRAMQ_LOG_LIB, else the library installed beside this module,
    else the system search path."""
    path = (path or os.environ.get("CRAMQ_LOG_LIB") or _installed_library()
            or ctypes.util.find_library("cramq_log_c"))
    if not path:
        raise CramqLogError("libcramq_log_c not found: install cramq (cmake --install), pass the library's "
                            "path (lib= or --lib) or set CRAMQ_LOG_LIB")
    try:
        lib = ctypes.CDLL(path)
    except OSError as e:
        raise CramqLogError("cannot load %s: %s" % (path, e)) from None
    P = ctypes.c_void_p
    sig = {
        "cramq_log_last_error": (ctypes.c_char_p, []),
        "cramq_log_writer_open": (ctypes.c_int, [ctypes.c_char_p, ctypes.c_char_p, ctypes.c_int, ctypes.c_int,
                                                 ctypes.POINTER(P)]),
        "cramq_log_writer_uuid": (None, [P, ctypes.c_char_p]),
        "cramq_log_writer_flush": (ctypes.c_int, [P]),
        "cramq_log_writer_close": (ctypes.c_int, [P]),
        "cramq_log_writer_free": (None, [P]),
        "cramq_log_now": (i64, [P]),
        "cramq_log_time_of_unix_ns": (i64, [P, i64]),
        "cramq_log_time_of_stamp": (i64, [P, i64, u32]),
        "cramq_log_set_stamp_origin": (None, [P, i64, u32]),
        "cramq_log_symbol": (u32, [P, ctypes.c_char_p]),
        "cramq_log_atom": (u32, [P, ctypes.c_char_p]),
        "cramq_log_integer": (u32, [P, i64]),
        "cramq_log_real": (u32, [P, dbl]),
        "cramq_log_string": (u32, [P, ctypes.c_char_p]),
        "cramq_log_compound": (u32, [P, ctypes.c_char_p, ctypes.POINTER(u32), ctypes.c_size_t]),
        "cramq_log_designator_ref": (u32, [P, u64]),
        "cramq_log_new_task_id": (u64, [P]),
        "cramq_log_new_designator_id": (u64, [P]),
        "cramq_log_new_failure_id": (u64, [P]),
        "cramq_log_task_begin": (None, [P, u64, u64, u32, u32, i64]),
        "cramq_log_task_status": (None, [P, u64, ctypes.c_int, i64]),
        "cramq_log_task_end": (None, [P, u64, ctypes.c_int, u32, i64]),
        "cramq_log_failure": (None, [P, u64, u64, u32, ctypes.POINTER(u32), ctypes.POINTER(u32), ctypes.c_size_t,
                                     i64]),
        "cramq_log_fluent": (None, [P, u32, u32, i64]),
        "cramq_log_designator_create": (None, [P, u64, ctypes.c_int, ctypes.POINTER(u32), ctypes.c_size_t, i64]),
        "cramq_log_designator_property": (None, [P, u64, u32, ctypes.c_int, i64]),
        "cramq_log_designator_resolve": (None, [P, u64, u32, i64]),
        "cramq_log_occasion_begin": (None, [P, u32, i64]),
        "cramq_log_occasion_end": (None, [P, u32, i64]),
        "cramq_log_event": (None, [P, u32, i64]),
        "cramq_log_pose": (None, [P, u32, i64, dbl, dbl, dbl, dbl, dbl, dbl, dbl]),
        "cramq_log_annotation": (None, [P, u32, ctypes.c_char_p, i64]),
    }
    for name, (res, args) in sig.items():
        f = getattr(lib, name)
        f.restype, f.argtypes = res, args
    return lib


class Writer:
    """One episode log. Symbols may be given as str (interned on the fly); terms are ids from
    atom()/compound()/... . Times are int nanoseconds since the episode start; an event's t defaults
    to now()."""

    def __init__(self, path, metadata=None, flush_interval_ms=50, compress=True, lib=None):
        self._lib = lib if lib is not None else load_library()
        handle = ctypes.c_void_p()
        meta = json.dumps(metadata or {}).encode()
        rc = self._lib.cramq_log_writer_open(path.encode(), meta, flush_interval_ms, 1 if compress else 0,
                                             ctypes.byref(handle))
        if rc != 0:
            raise CramqLogError(self._lib.cramq_log_last_error().decode())
        self._w = handle
        self._symbols = {}

    def _check(self, rc):
        if rc != 0:
            raise CramqLogError(self._lib.cramq_log_last_error().decode())

    def _id(self, value, what):
        if value == 0:
            raise CramqLogError("could not intern " + what)
        return value

    def _sym(self, s):
        if isinstance(s, int):
            return s
        if s not in self._symbols:
            self._symbols[s] = self._id(self._lib.cramq_log_symbol(self._w, s.encode()), repr(s))
        return self._symbols[s]

    # --- episode time ---
    def now(self):
        """Episode time of now, by the monotonic clock (0 when the writer opened)."""
        return self._lib.cramq_log_now(self._w)

    def stamp(self, sec, nanosec=0):
        """Episode time of a ROS-style stamp {sec, nanosec}."""
        return self._lib.cramq_log_time_of_stamp(self._w, sec, nanosec)

    def set_stamp_origin(self, sec, nanosec=0):
        """Makes the stamp {sec, nanosec} episode time 0 (for simulated time)."""
        self._lib.cramq_log_set_stamp_origin(self._w, sec, nanosec)

    def unix_time(self, ns):
        """Episode time of a system-clock time in ns since the Unix epoch (time.time_ns())."""
        return self._lib.cramq_log_time_of_unix_ns(self._w, ns)

    def _t(self, t):
        return self.now() if t is None else t

    @property
    def uuid(self):
        buf = ctypes.create_string_buffer(37)
        self._lib.cramq_log_writer_uuid(self._w, buf)
        return buf.value.decode()

    # --- terms ---
    def atom(self, name):
        return self._id(self._lib.cramq_log_atom(self._w, name.encode()), name)

    def integer(self, v):
        return self._id(self._lib.cramq_log_integer(self._w, v), str(v))

    def real(self, v):
        return self._id(self._lib.cramq_log_real(self._w, v), str(v))

    def string(self, v):
        return self._id(self._lib.cramq_log_string(self._w, v.encode()), repr(v))

    def compound(self, functor, *args):
        arr = (u32 * len(args))(*args)
        return self._id(self._lib.cramq_log_compound(self._w, functor.encode(), arr, len(args)), functor)

    def designator_ref(self, d):
        return self._id(self._lib.cramq_log_designator_ref(self._w, d), "Desig#%d" % d)

    def new_task_id(self):
        return self._lib.cramq_log_new_task_id(self._w)

    def new_designator_id(self):
        return self._lib.cramq_log_new_designator_id(self._w)

    def new_failure_id(self):
        return self._lib.cramq_log_new_failure_id(self._w)

    # --- events ---
    def task_begin(self, task, parent, name, goal=0, t=None):
        self._lib.cramq_log_task_begin(self._w, task, parent, self._sym(name), goal, self._t(t))

    def task_status(self, task, status, t=None):
        self._lib.cramq_log_task_status(self._w, task, _STATUSES[status], self._t(t))

    def task_end(self, task, outcome, result=0, t=None):
        self._lib.cramq_log_task_end(self._w, task, _STATUSES[outcome], result, self._t(t))

    def failure(self, failure, task, cls, attributes=(), t=None):
        names = (u32 * len(attributes))(*[self._sym(n) for n, _ in attributes])
        values = (u32 * len(attributes))(*[v for _, v in attributes])
        self._lib.cramq_log_failure(self._w, failure, task, self._sym(cls), names, values, len(attributes),
                                   self._t(t))

    def fluent(self, name, value, t=None):
        self._lib.cramq_log_fluent(self._w, self._sym(name), value, self._t(t))

    def designator_create(self, d, dtype, properties, t=None):
        arr = (u32 * len(properties))(*properties)
        self._lib.cramq_log_designator_create(self._w, d, _DESIGNATOR_TYPES[dtype], arr, len(properties), self._t(t))

    def designator_property(self, d, prop, asserted, t=None):
        self._lib.cramq_log_designator_property(self._w, d, prop, 1 if asserted else 0, self._t(t))

    def designator_resolve(self, d, value, t=None):
        self._lib.cramq_log_designator_resolve(self._w, d, value, self._t(t))

    def occasion_begin(self, occasion, t=None):
        self._lib.cramq_log_occasion_begin(self._w, occasion, self._t(t))

    def occasion_end(self, occasion, t=None):
        self._lib.cramq_log_occasion_end(self._w, occasion, self._t(t))

    def event(self, event, t=None):
        self._lib.cramq_log_event(self._w, event, self._t(t))

    def pose(self, frame, t, position, orientation):
        """t is required here (None: now): poses come from sensors with their own stamps."""
        t = self._t(t)
        x, y, z = position
        qw, qx, qy, qz = orientation
        self._lib.cramq_log_pose(self._w, self._sym(frame), t, x, y, z, qw, qx, qy, qz)

    def annotation(self, key, text, t=None):
        self._lib.cramq_log_annotation(self._w, self._sym(key), text.encode(), self._t(t))

    def flush(self):
        self._check(self._lib.cramq_log_writer_flush(self._w))

    def close(self):
        if self._w:
            rc = self._lib.cramq_log_writer_close(self._w)
            self._lib.cramq_log_writer_free(self._w)
            self._w = None
            self._check(rc)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False


def log_demo_episode(path, lib=None):
    """Fetch a cup from the counter to the table, with one failed perception and a retry."""
    ms = 1_000_000
    with Writer(path, metadata={"name": "python-demo", "scenario": "fetch-cup", "executor": "cramq_log.py"},
                lib=lib) as w:
        robot, cup, counter, table = (w.atom(a) for a in ("Robot", "Cup1", "Counter", "Table"))
        top = w.new_task_id()
        w.task_begin(top, 0, "fetch", w.compound("Achieve", w.compound("ObjectPlacedAt", cup, table)), 0)
        nav = w.new_task_id()
        w.task_begin(nav, top, "navigate", w.compound("Achieve", w.compound("Loc", robot, counter)), 1 * ms)
        for i in range(100):  # one second of 100 Hz poses while driving
            w.pose("Robot", (1 + i * 10) * ms, (i * 0.01, 0.0, 0.0), (1.0, 0.0, 0.0, 0.0))
        w.task_end(nav, "Done", t=1001 * ms)
        w.occasion_begin(w.compound("Loc", robot, counter), 1001 * ms)
        d = w.new_designator_id()
        green = w.compound("Color", w.atom("Green"))
        w.designator_create(d, "object", [w.compound("Type", w.atom("Cup"))], 1002 * ms)
        perceive = w.new_task_id()
        w.task_begin(perceive, top, "perceive", w.compound("Perceive", w.compound("ObjectVisible", cup)), 1003 * ms)
        f = w.new_failure_id()
        w.failure(f, perceive, "ObjectNotFound", [("designator", w.designator_ref(d))], 1100 * ms)
        w.task_end(perceive, "Failed", t=1100 * ms)
        retry = w.new_task_id()
        w.task_begin(retry, top, "perceive", w.compound("Perceive", w.compound("ObjectVisible", cup)), 1200 * ms)
        w.designator_property(d, green, True, 1300 * ms)
        w.designator_resolve(d, cup, 1300 * ms)
        w.event(w.compound("ObjectPerceived", cup), 1300 * ms)
        w.task_end(retry, "Done", t=1301 * ms)
        w.fluent("gripper-state", w.atom("Closed"), 1400 * ms)
        w.annotation("note", "logged from Python via ctypes", 1500 * ms)
        w.task_status(top, "Active", 1500 * ms)
        w.task_end(top, "Done", t=2000 * ms)
        return w.uuid


def main(argv):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--lib", help="path of libcramq_log_c.so (default: $CRAMQ_LOG_LIB or the system path)")
    p.add_argument("out", help="log file to write")
    a = p.parse_args(argv)
    try:
        uuid = log_demo_episode(a.out, lib=load_library(a.lib))
    except CramqLogError as e:
        print("cramq_log.py: %s" % e, file=sys.stderr)
        return 2
    print("wrote %s (episode %s)" % (a.out, uuid))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
