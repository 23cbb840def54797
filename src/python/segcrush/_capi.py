"""ctypes declarations of libsegcrush.so (include/segcrush/segcrush.h).

ctypes, not cffi or a compiled extension: it is in the standard library, so
the module needs no compiler and no build step of its own and works with any
python3 that can load the library; a CDLL call releases the GIL for as long
as the C function runs, which is what lets threads run scenes at once. The
run itself never calls back into Python (the library keeps the outputs,
sc_run_collect), so nothing takes the GIL during a run.
"""
import ctypes
import glob
import os

SC_OK, SC_ERR_RUN, SC_ERR_SCENE, SC_ERR_IO, SC_INTERRUPTED = 0, 1, 2, 3, 4


def _candidates():
    env = os.environ.get("SEGCRUSH_LIBRARY")
    if env:
        yield env
        return
    here = os.path.dirname(os.path.abspath(__file__))
    try:  # installed: _installed.py (written by cmake) says where LIBDIR is
        from ._installed import LIBRARY_DIR
        dirs = [os.path.join(here, LIBRARY_DIR)]
    except ImportError:  # the build tree: build/python/segcrush -> build
        dirs = [os.path.join(here, "..", "..")]
    for d in dirs:
        found = sorted(glob.glob(os.path.join(d, "libsegcrush.so.*")), key=len)  # the SONAME's link first
        if found:
            yield os.path.normpath(found[0])
    yield "libsegcrush.so"  # wherever the system's loader finds it


def _load():
    errors = []
    for path in _candidates():
        try:
            return ctypes.CDLL(path), path
        except OSError as e:
            errors.append(str(e))
    raise ImportError("segcrush: libsegcrush.so cannot be loaded (set SEGCRUSH_LIBRARY to its path): "
                      + "; ".join(errors))


lib, library_path = _load()

c_double_p = ctypes.POINTER(ctypes.c_double)
sig_atomic_t = ctypes.c_int  # glibc's sig_atomic_t

RHS_HOOK = ctypes.CFUNCTYPE(None, ctypes.c_void_p, ctypes.c_double, ctypes.c_int, c_double_p, ctypes.c_int,
                            ctypes.c_int)


class RunOptions(ctypes.Structure):
    _fields_ = [("quiet", ctypes.c_int),
                ("rhs_hook", RHS_HOOK),
                ("hook_data", ctypes.c_void_p),
                ("stop", ctypes.POINTER(sig_atomic_t)),
                ("restart_at", ctypes.c_double),
                # zeros beyond the members above: a library whose options
                # gained members (the header says they are appended) reads
                # them as unset rather than as whatever followed in memory
                ("_room", ctypes.c_char * 256)]


class RunReport(ctypes.Structure):
    _fields_ = [("status", ctypes.c_int),
                ("t_final", ctypes.c_double),
                ("steps", ctypes.c_long), ("failed_steps", ctypes.c_long), ("rhs_evals", ctypes.c_long),
                ("error_test_fails", ctypes.c_long), ("conv_fails", ctypes.c_long),
                ("rhs_explicit", ctypes.c_long), ("rhs_implicit", ctypes.c_long),
                ("newton_iters", ctypes.c_long), ("lin_setups", ctypes.c_long), ("jac_evals", ctypes.c_long),
                ("klu_factorizations", ctypes.c_long),
                ("last_step", ctypes.c_double),
                ("heun_dt_limit", ctypes.c_double),
                ("events", ctypes.c_long),
                ("volume_moved", ctypes.c_double),
                ("wall_seconds", ctypes.c_double),
                ("max_sum_error", ctypes.c_double),
                ("nterms", ctypes.c_int),
                ("term_names", (ctypes.c_char * 32) * 16),
                ("term_share", ctypes.c_double * 16),
                ("rhs_seconds_per_eval", ctypes.c_double),
                ("checkpoints", ctypes.c_long),
                ("t_checkpoint", ctypes.c_double),
                ("signal", ctypes.c_int),
                ("reason", ctypes.c_char * 1024),
                ("_room", ctypes.c_char * 4096)]  # what a later library may append: never written past


class EventRecord(ctypes.Structure):
    _fields_ = [("t", ctypes.c_double), ("kind", ctypes.c_char_p), ("species", ctypes.c_int),
                ("cells", ctypes.c_int), ("volume", ctypes.c_double)]


def _fn(name, restype, *argtypes):
    f = getattr(lib, name)
    f.restype = restype
    f.argtypes = list(argtypes)
    return f


P = ctypes.c_void_p
char_pp = ctypes.POINTER(ctypes.c_char_p)
size_t = ctypes.c_size_t

version = _fn("sc_version", ctypes.c_char_p)
scene_load = _fn("sc_scene_load", ctypes.c_int, ctypes.c_char_p, char_pp, size_t, ctypes.POINTER(P),
                 ctypes.c_char_p, size_t)
scene_load_text = _fn("sc_scene_load_text", ctypes.c_int, ctypes.c_char_p, size_t, ctypes.c_char_p, char_pp,
                      size_t, ctypes.POINTER(P), ctypes.c_char_p, size_t)
scene_free = _fn("sc_scene_free", None, ctypes.POINTER(P))
scene_resolve_dt = _fn("sc_scene_resolve_dt", ctypes.c_int, P, ctypes.c_char_p, size_t)
scene_name = _fn("sc_scene_name", ctypes.c_char_p, P)
scene_output_dir = _fn("sc_scene_output_dir", ctypes.c_char_p, P)
scene_species = _fn("sc_scene_species", ctypes.c_int, P)
scene_cells = _fn("sc_scene_cells", ctypes.c_int, P)
scene_columns = _fn("sc_scene_columns", ctypes.c_int, P)
scene_species_name = _fn("sc_scene_species_name", ctypes.c_char_p, P, ctypes.c_int)
scene_species_size = _fn("sc_scene_species_size", ctypes.c_double, P, ctypes.c_int)
scene_width = _fn("sc_scene_width", ctypes.c_double, P)
scene_scales = _fn("sc_scene_scales", ctypes.c_int, P, c_double_p, c_double_p)
run_collect = _fn("sc_run_collect", ctypes.c_int, P, ctypes.POINTER(RunOptions), ctypes.c_int, ctypes.POINTER(P),
                  ctypes.POINTER(RunReport), ctypes.c_char_p, size_t)
results_outputs = _fn("sc_results_outputs", ctypes.c_long, P)
results_times = _fn("sc_results_times", c_double_p, P)
results_phi = _fn("sc_results_phi", c_double_p, P)
results_field = _fn("sc_results_field", c_double_p, P)
results_events = _fn("sc_results_events", ctypes.c_long, P)
results_event = _fn("sc_results_event", ctypes.c_int, P, ctypes.c_long, ctypes.POINTER(EventRecord))
results_summary = _fn("sc_results_summary", ctypes.c_char_p, P)
results_observables = _fn("sc_results_observables", c_double_p, P)
scene_observables = _fn("sc_scene_observables", ctypes.c_int, P)
scene_observable_name = _fn("sc_scene_observable_name", ctypes.c_char_p, P, ctypes.c_int)
results_free = _fn("sc_results_free", None, ctypes.POINTER(P))
sweep_run = _fn("sc_sweep_run", ctypes.c_int, ctypes.c_char_p, char_pp, size_t, ctypes.c_char_p, ctypes.c_int,
                ctypes.c_int, ctypes.POINTER(sig_atomic_t), ctypes.c_char_p, size_t, ctypes.c_char_p, size_t)
fit_run = _fn("sc_fit", ctypes.c_int, ctypes.c_char_p, char_pp, size_t, ctypes.c_char_p, ctypes.c_int,
              ctypes.c_int, ctypes.POINTER(sig_atomic_t), ctypes.c_char_p, size_t, ctypes.c_char_p, size_t)


def strings(items):
    """A char ** of the given str items (kept alive by the returned array)."""
    arr = (ctypes.c_char_p * max(len(items), 1))()
    for k, s in enumerate(items):
        arr[k] = s.encode()
    return arr
