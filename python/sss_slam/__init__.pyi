# Type stubs of sss_slam (the package and its C++ core).
import os
from typing import Any, Callable, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

PathLike = Union[str, os.PathLike[str]]
__version__: str

class InputError(ValueError):
    """Bad input: the library's one-line message naming the file, line or option."""

class Cancelled(KeyboardInterrupt):
    """The run was cancelled (Ctrl-C) between two stages."""

class Survey:
    @property
    def name(self) -> str: ...
    @property
    def num_swaths(self) -> int: ...
    @property
    def num_pings(self) -> int: ...
    @property
    def bins_per_side(self) -> int: ...
    @property
    def swath_names(self) -> list[str]: ...
    @property
    def notes(self) -> list[str]:
        """Conversion notes of read_survey (dropped pings, defaults used)."""
    def waterfall(self, swath: int) -> npt.NDArray[np.float32]:
        """Raw waterfall of `swath` (pings x 2*bins_per_side, port then starboard), read-only view."""
    @property
    def navigation(self) -> np.ndarray:
        """Logged navigation: structured array swath, ping, time_s, north_m, east_m, down_m,
        roll_rad, pitch_rad, yaw_rad, altitude_m, speed_mps (world NED, body origin)."""
    @property
    def truth_trajectory(self) -> Optional[np.ndarray]: ...
    @property
    def origin(self) -> Optional[tuple[float, float, float]]:
        """Latitude, longitude (deg, WGS 84) and ellipsoidal height (m) of the world origin."""

class RunResult:
    @property
    def survey(self) -> Survey: ...
    @property
    def trajectory_dr(self) -> np.ndarray: ...
    @property
    def trajectory_slam(self) -> np.ndarray: ...
    @property
    def trajectory_slam_all(self) -> Optional[np.ndarray]:
        """Every recorded ping (turns too) in time order, corrected (swath 0, ping = index), as
        trajectory_slam_all.csv."""
    @property
    def matches(self) -> np.ndarray:
        """swath_a, ping_a, bin_a, swath_b, ping_b, bin_b, score (raw waterfall pixels)."""
    @property
    def loop_closures(self) -> np.ndarray:
        """Every relative-pose problem: swaths and pings, relative pose x_m ... yaw_rad, sigmas,
        matches, disagreement before/after (m) and outcome (bytes: b'accepted', ...)."""
    def canonical_image(self, swath: int) -> npt.NDArray[np.float32]: ...
    def mosaic(self, which: str) -> Optional[npt.NDArray[np.float32]]:
        """'dr' or 'slam' mosaic intensity (NaN = no data), when kept in memory."""
    def mosaic_grid(self, which: str) -> Optional[dict[str, float]]: ...
    @property
    def stages(self) -> list[dict[str, Any]]: ...
    @property
    def ate_m(self) -> Optional[dict[str, float]]: ...
    @property
    def notes(self) -> list[str]: ...
    @property
    def out(self) -> Optional[str]: ...
    @property
    def files_written(self) -> list[str]: ...
    @property
    def seconds(self) -> float: ...
    @property
    def run_json(self) -> dict[str, Any]: ...

class MatchResult:
    @property
    def matches(self) -> np.ndarray: ...
    @property
    def overlapping_pairs(self) -> list[tuple[int, int]]: ...
    def canonical_image(self, swath: int) -> npt.NDArray[np.float32]: ...

class ClosureResult:
    @property
    def loop_closures(self) -> np.ndarray: ...
    @property
    def accepted(self) -> int: ...
    @property
    def problems(self) -> int: ...

def relative_poses(survey: Survey, matched: MatchResult, *, threads: int = ..., **options: Any) -> ClosureResult: ...
def pose_graph(survey: Survey, closures: ClosureResult, *, fixes: Union[None, PathLike, Sequence[PathLike]] = ...,
               crs: str = ..., threads: int = ..., **options: Any) -> np.ndarray: ...
def config_defaults() -> dict[str, dict[str, Any]]: ...
def read_survey(input: PathLike, *, bins_per_side: int = ..., frequency: str = ..., navigation: str = ...,
                altitude: str = ..., split: str = ..., max_turn_deg: float = ..., crs: str = ...) -> Survey: ...
def run(input: PathLike, out: Optional[PathLike] = ..., *,
        fixes: Union[None, PathLike, Sequence[PathLike]] = ..., use_folder_fixes: bool = ...,
        config: Optional[PathLike] = ..., trajectory: Optional[PathLike] = ..., truth: bool = ...,
        bins_per_side: int = ..., frequency: str = ..., navigation: str = ..., altitude: str = ...,
        split: str = ..., max_turn_deg: float = ..., crs: str = ..., seabed: str = ...,
        ground_bin_m: float = ..., nadir_mask_bins: int = ..., outer_mask_bins: int = ...,
        resolution_m: float = ..., mosaics: bool = ..., keep_mosaics: Optional[bool] = ...,
        loop_closures: bool = ..., oracle: bool = ..., depth_prior: bool = ..., batch: bool = ...,
        threads: int = ..., progress: Optional[Callable[[str, float], None]] = ...,
        **options: Any) -> RunResult: ...
def match(survey: Survey, *, seabed: str = ..., ground_bin_m: float = ..., nadir_mask_bins: int = ...,
          outer_mask_bins: int = ..., threads: int = ..., **options: Any) -> MatchResult: ...
def simulate(preset: str = ..., seed: Optional[int] = ..., out: Optional[PathLike] = ..., *,
             config: Optional[PathLike] = ..., previews: bool = ..., threads: int = ...) -> Survey: ...
def evaluate(run_dir: PathLike, *, truth: Optional[PathLike] = ..., reference: Optional[PathLike] = ...,
             annotations: Optional[PathLike] = ..., segment_length_m: float = ...,
             correct_distance_m: float = ..., write: bool = ..., report: bool = ...) -> dict[str, Any]: ...
def presets() -> list[str]: ...
