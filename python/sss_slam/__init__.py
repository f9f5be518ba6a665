"""sss_slam: side-scan sonar SLAM from Python.

Read XTF / JSF files or survey folders, simulate surveys with ground truth, run the whole
pipeline (canonical images, matches, loop closures, pose graph, mosaics) or single stages, and
evaluate runs. The work is done by the C++ library; long stages release the GIL.

    import sss_slam
    r = sss_slam.run("survey.xtf", out="run")
    r.trajectory_slam            # structured array: swath, ping, time_s, north_m, east_m, ...

Options of the run config file (``sss-slam run --print-config``) are keyword arguments with the
same names and defaults, e.g. ``run(path, sigma_range_m=0.2, acceptance="disagreement_reduction")``,
or per section: ``run(path, relative_pose={"sigma_range_m": 0.2})``. Errors are
:class:`InputError` (a ``ValueError``) with the library's one-line message.
"""

from __future__ import annotations

import os
from typing import Any, Callable, Iterable, Mapping, Optional, Sequence, Union

from . import _core
from ._core import Cancelled, ClosureResult, InputError, MatchResult, RunResult, Survey

__all__ = [
    "Cancelled",
    "ClosureResult",
    "InputError",
    "MatchResult",
    "RunResult",
    "Survey",
    "config_defaults",
    "evaluate",
    "match",
    "pose_graph",
    "presets",
    "read_survey",
    "relative_poses",
    "run",
    "simulate",
]

__version__ = "0.1.0"

PathLike = Union[str, "os.PathLike[str]"]

_SECTIONS = ("matching", "relative_pose", "pose_graph")


def _config_keys():
    # (section, key, default value as YAML text, type, doc), in the config file's order.
    return _core.config_keys()


def config_defaults() -> dict:
    """Every run config key with its default, per section: {section: {key: value}}."""
    convert = {"float": float, "int": int, "bool": lambda v: v == "true", "str": str}
    out: dict = {s: {} for s in _SECTIONS}
    for section, key, value, kind, _doc in _config_keys():
        out[section][key] = convert[kind](value)
    return out


def _yaml_scalar(value: Any, name: str) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (int, float)):
        return repr(float(value)) if isinstance(value, float) else str(value)
    if isinstance(value, str) and value.replace("_", "").isalnum():
        return value
    raise InputError(f"keyword argument {name}: expected a number, true/false or a name, got {value!r}")


def _config_entries(options: Mapping[str, Any]) -> list:
    """(section, key, yaml value) for the config keys among `options` (flat or per section)."""
    by_key: dict = {}
    for section, key, *_ in _config_keys():
        by_key.setdefault(key, []).append(section)
    entries = []
    for name, value in options.items():
        if name in _SECTIONS:
            if not isinstance(value, Mapping):
                raise InputError(f"keyword argument {name}: expected a dict of {name} keys")
            for key, v in value.items():
                entries.append((name, key, _yaml_scalar(v, f"{name}.{key}")))
            continue
        sections = by_key.get(name)
        if not sections:
            raise InputError(f"unknown keyword argument '{name}' (see sss_slam.config_defaults())")
        if len(sections) > 1:
            raise InputError(f"keyword argument '{name}' is in sections {', '.join(sections)}: "
                             f"give it as {sections[0]}={{'{name}': ...}}")
        entries.append((sections[0], name, _yaml_scalar(value, name)))
    return entries


def _source(input: PathLike, *, trajectory: Optional[PathLike] = None, truth: bool = False,
            bins_per_side: int = 1301, frequency: str = "low", navigation: str = "auto",
            altitude: str = "auto", split: str = "turns", max_turn_deg: float = 30.0,
            crs: str = "") -> dict:
    path = os.fspath(input)
    if not os.path.exists(path):
        raise InputError(f"{path}: no such survey folder or recording")
    return {"input": path, "trajectory": os.fspath(trajectory) if trajectory else "", "truth": truth,
            "bins_per_side": bins_per_side, "frequency": frequency, "navigation": navigation,
            "altitude": altitude, "split": split, "max_turn_deg": float(max_turn_deg), "crs": crs}


def read_survey(input: PathLike, *, bins_per_side: int = 1301, frequency: str = "low",
                navigation: str = "auto", altitude: str = "auto", split: str = "turns",
                max_turn_deg: float = 30.0, crs: str = "") -> Survey:
    """Reads a survey folder, or an XTF or JSF recording converted on the fly (one swath per line).

    ``bins_per_side``: pings with more bins per side are averaged down to this many (0 = keep).
    The other options are those of ``sss-slam import`` (``--frequency`` ...). Conversion notes
    (dropped pings, defaults used) are in the survey's ``notes``.
    """
    return _core.read_survey(_source(input, bins_per_side=bins_per_side, frequency=frequency,
                                     navigation=navigation, altitude=altitude, split=split,
                                     max_turn_deg=max_turn_deg, crs=crs))


def _request(out: Optional[PathLike], fixes, use_folder_fixes: bool, config,
             keep_mosaics: bool, seabed: str, ground_bin_m: float, nadir_mask_bins: int,
             outer_mask_bins: int, resolution_m: float, mosaics: bool, loop_closures: bool,
             oracle: bool, depth_prior: bool, batch: bool, threads: int, source: dict,
             options: Mapping[str, Any]) -> dict:
    if isinstance(fixes, (str, os.PathLike)):
        fixes = [fixes]
    fix_files = [os.fspath(f) for f in (fixes or [])]
    for f in fix_files:
        if not os.path.isfile(f):
            raise InputError(f"{f}: no such position-fix file")
    if config is not None and not os.path.isfile(os.fspath(config)):
        raise InputError(f"{os.fspath(config)}: no such config file")
    request = dict(source)
    request.update({
        "out": os.fspath(out) if out is not None else "", "fixes": fix_files,
        "folder_fixes": use_folder_fixes, "config": os.fspath(config) if config is not None else "",
        "options": _config_entries(options), "keep_mosaics": keep_mosaics, "seabed": seabed,
        "ground_bin_m": float(ground_bin_m), "nadir_mask_bins": int(nadir_mask_bins),
        "outer_mask_bins": int(outer_mask_bins), "resolution_m": float(resolution_m),
        "mosaics": mosaics, "loop_closures": loop_closures, "oracle": oracle,
        "depth_prior": depth_prior, "batch": batch, "threads": int(threads)})
    return request


def run(input: PathLike, out: Optional[PathLike] = None, *,
        fixes: Union[None, PathLike, Sequence[PathLike]] = None, use_folder_fixes: bool = True,
        config: Optional[PathLike] = None, trajectory: Optional[PathLike] = None, truth: bool = False,
        bins_per_side: int = 1301, frequency: str = "low", navigation: str = "auto",
        altitude: str = "auto", split: str = "turns", max_turn_deg: float = 30.0, crs: str = "",
        seabed: str = "flat", ground_bin_m: float = 0.0, nadir_mask_bins: int = 10,
        outer_mask_bins: int = 90, resolution_m: float = 0.25, mosaics: bool = True,
        keep_mosaics: Optional[bool] = None, loop_closures: bool = True, oracle: bool = False,
        depth_prior: bool = True, batch: bool = False, threads: int = 0,
        progress: Optional[Callable[[str, float], None]] = None, **options: Any) -> RunResult:
    """Runs every stage of ``sss-slam run`` on a survey folder or an XTF/JSF file.

    With ``out``, writes the run folder exactly as the CLI does (byte-identical files, except the
    timings in run.json), through a temporary folder renamed at the end. Without ``out`` nothing
    is written and the mosaics are kept in memory (``keep_mosaics`` defaults to ``out is None``).

    ``fixes``: position-fix CSVs (default: the survey folder's fixes.csv unless
    ``use_folder_fixes=False``). ``config``: a run config YAML file, applied before the keyword
    options. ``progress(stage, fraction)`` is called between stages; Ctrl-C cancels at the next
    stage (:class:`Cancelled`). Every other keyword is a run config key (see
    :func:`config_defaults`). Returns a :class:`RunResult`.
    """
    source = _source(input, trajectory=trajectory, truth=truth, bins_per_side=bins_per_side,
                     frequency=frequency, navigation=navigation, altitude=altitude, split=split,
                     max_turn_deg=max_turn_deg, crs=crs)
    if keep_mosaics is None:
        keep_mosaics = out is None
    request = _request(out, fixes, use_folder_fixes, config, keep_mosaics, seabed, ground_bin_m,
                       nadir_mask_bins, outer_mask_bins, resolution_m, mosaics, loop_closures, oracle,
                       depth_prior, batch, threads, source, options)
    return _core.run(request, progress)


def _stage_request(threads: int, options: Mapping[str, Any], fixes=None, crs: str = "", seabed: str = "flat",
                   ground_bin_m: float = 0.0, nadir_mask_bins: int = 10, outer_mask_bins: int = 90) -> dict:
    """The request of a single stage on a survey already read (its source is not used)."""
    source = {"input": ".", "trajectory": "", "truth": False, "bins_per_side": 0, "frequency": "low",
              "navigation": "auto", "altitude": "auto", "split": "turns", "max_turn_deg": 30.0, "crs": crs}
    return _request(None, fixes, False, None, False, seabed, ground_bin_m, nadir_mask_bins, outer_mask_bins,
                    0.25, False, True, False, True, False, threads, source, options)


def match(survey: Survey, *, seabed: str = "flat", ground_bin_m: float = 0.0, nadir_mask_bins: int = 10,
          outer_mask_bins: int = 90, threads: int = 0, **options: Any) -> MatchResult:
    """The match stage alone (canonical images, keypoints, matches) along the survey's logged
    navigation. Keywords: the front-end options and the ``matching`` config keys."""
    request = _stage_request(threads, options, seabed=seabed, ground_bin_m=ground_bin_m,
                             nadir_mask_bins=nadir_mask_bins, outer_mask_bins=outer_mask_bins)
    return _core.match(survey, request)


def relative_poses(survey: Survey, matched: MatchResult, *, threads: int = 0, **options: Any) -> ClosureResult:
    """The relative-pose stage alone: every two-ping problem of `matched`'s matches, solved and
    tested (``relative_pose`` config keys), along the survey's logged navigation."""
    return _core.relative_poses(survey, matched, _stage_request(threads, options))


def pose_graph(survey: Survey, closures: ClosureResult, *, fixes=None, crs: str = "", threads: int = 0,
               **options: Any):
    """The pose-graph stage alone on the accepted closures (and position fixes, if given); returns
    the corrected trajectory as a structured array. Marks the closures the graph rejects on
    `closures`. ``pose_graph`` config keys as keywords."""
    return _core.pose_graph(survey, closures, _stage_request(threads, options, fixes, crs))


def simulate(preset: str = "small", seed: Optional[int] = 1, out: Optional[PathLike] = None, *,
             config: Optional[PathLike] = None, previews: bool = False, threads: int = 0) -> Survey:
    """Simulates a survey with ground truth (``sss-slam simulate``); writes the survey folder when
    ``out`` is given (with previews only if asked). Presets: :func:`presets`."""
    if config is not None and not os.path.isfile(os.fspath(config)):
        raise InputError(f"{os.fspath(config)}: no such config file")
    return _core.simulate(preset, seed, os.fspath(config) if config is not None else "",
                          os.fspath(out) if out is not None else "", previews, int(threads))


def evaluate(run_dir: PathLike, *, truth: Optional[PathLike] = None, reference: Optional[PathLike] = None,
             annotations: Optional[PathLike] = None, segment_length_m: float = 100.0,
             correct_distance_m: float = 1.0, write: bool = True, report: bool = True) -> dict:
    """Measures a run folder (``sss-slam evaluate``) and returns metrics.json's content as a dict.

    With ``write`` (default) metrics.json and, with ``report``, report.html are written into the
    run folder as the CLI does."""
    path = os.fspath(run_dir)
    if not os.path.isdir(path):
        raise InputError(f"{path}: no such run folder")
    metrics, _note = _core.evaluate(path, {
        "truth": os.fspath(truth) if truth else "", "reference": os.fspath(reference) if reference else "",
        "annotations": os.fspath(annotations) if annotations else "",
        "segment_length_m": float(segment_length_m), "correct_distance_m": float(correct_distance_m)},
        write, report)
    return metrics


def presets() -> list:
    """The simulator's built-in presets."""
    return list(_core.presets())
