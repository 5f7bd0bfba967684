"""Type stubs of the cutfold module (src/python/module.cpp): certified
bijective maps of triangulated surfaces onto the unit square.

Arrays are numpy: V float64 (n, 3) vertex positions, F int64 (m, 3)
triangles on V (0-based), UV float64 (k, 2), FUV int64 (m, 3) triangles on
UV. Every error is a cutfold.Error subclass named for its kind; IoError is
an OSError too. Paths are str, bytes or os.PathLike.
"""
import os
from typing import Any, Dict, List, Optional, Tuple, Union, overload

import numpy as np
import numpy.typing as npt

__version__: str

PathArg = Union[str, bytes, "os.PathLike[str]", "os.PathLike[bytes]"]
ArrayLike = npt.ArrayLike
Floats = npt.NDArray[np.float64]
Ints = npt.NDArray[np.int64]

class Error(Exception):
    kind: str

class IoError(Error, OSError): ...
class ParseError(Error): ...
class NonFiniteError(Error): ...
class BadIndexError(Error): ...
class DegenerateFaceError(Error): ...
class NotManifoldError(Error): ...
class NonOrientableError(Error): ...
class HasBoundaryError(Error): ...
class NotConnectedError(Error): ...
class EmptyError(Error): ...
class UnsupportedError(Error): ...
class NotCertifiedError(Error): ...
class InternalError(Error): ...

class Map:
    """A certified map: uv per disc vertex, fuv per face, and the certificate."""
    uv: Floats                  # (N, 2): the written doubles, one row per disc vertex
    fuv: Ints                   # (M, 3): each face's rows of uv, counter-clockwise
    input_face: Ints            # (M,): the row of the input F each face lies in
    on_input_mesh: bool         # no chord was split: uv per corner of the input F
    vertex_of_uv: Ints          # (N,): the row of V under each uv row, -1 for added points
    points: Floats              # (P, 3): the surface points
    point_of_uv: Ints           # (N,): the row of points under each uv row
    certificate: Dict[str, Any]  # what NAME.certificate.json holds
    needs_exact_side_file: bool  # only the exact coordinates certify
    files: Dict[str, str]       # write_texture: the files written, by kind

class Patch:
    """A control net placed through the certified map, and the surface over it."""
    grid: int
    net: Floats                 # (N*N, 3) control points
    net_face: Ints              # (N*N,) the map's face holding each
    net_bary: Floats            # (N*N, 3) its barycentric coordinates there
    points: Floats              # the tessellated surface's points
    normals: Floats
    faces: Ints
    report: Dict[str, Any]      # what NAME.patch.json holds
    map: Map                    # the certified map used

class Morph:
    """Two certified maps, their common refinement, frames and the verified correspondence."""
    uv: Floats                  # (P, 2) the overlay's points in the square
    on_a: Floats                # (P, 3) each refinement vertex on A
    on_b: Floats                # (P, 3) the same vertex on B
    triangles: Ints             # (T, 3) the refinement's triangles
    frame_triangles: Ints       # (T, 3) the frames' triangles (closed when seamless)
    face_a: Ints
    bary_a: Floats
    face_b: Ints
    bary_b: Floats
    frames: List[Tuple[Floats, Floats]]  # (points, normals) per frame, A first
    report: Dict[str, Any]      # what NAME.morph.json holds
    a: Map
    b: Map
    def write_correspondence(self, path: PathArg) -> None: ...

def load(path: PathArg) -> Tuple[Floats, Ints]:
    """The connected surface of a mesh file (.off .obj .ply .stl) as (V, F), validated."""

def texture(V: ArrayLike, F: ArrayLike, drawing: str = "optimized", boundary: str = "square",
            cut: str = "short-loops", weights: str = "") -> Map:
    """Maps (V, F) onto the unit square, certified, writing nothing."""

def write_texture(V: ArrayLike, F: ArrayLike, out_dir: PathArg, name: str = "mesh", drawing: str = "optimized",
                  boundary: str = "square", cut: str = "short-loops", weights: str = "",
                  image: Optional[PathArg] = None, picture_size: int = 600) -> Map:
    """Maps (V, F) as texture() does and writes what `cutfold texture` writes into out_dir."""

def certify(V: ArrayLike, F: ArrayLike, UV: ArrayLike, FUV: ArrayLike, gutter: Optional[float] = None,
            texture_size: int = 1024) -> Dict[str, Any]:
    """The exact injectivity verdict on any tool's uv map (as `cutfold certify`).

    V (n, 3) float64, F (m, 3) int, UV (k, 2) float64, FUV (m, 3) int: the surface and its uv per face corner.
    gutter: texels at texture_size pixels; when given, the result's 'gutter' holds the atlas verdict of
    `cutfold certify --gutter` (held, close_pairs, witnesses, closest_texels: inf when no two charts are
    within search_texels). Raises ValueError for a negative gutter or a texture size below 1.
    """

@overload
def quality(map: Map) -> Dict[str, Any]: ...
@overload
def quality(V: ArrayLike, F: ArrayLike, UV: ArrayLike, FUV: ArrayLike) -> Dict[str, Any]: ...

def patch(V: ArrayLike, F: ArrayLike, grid: int = 70, surface: str = "interpolating", resolution: int = 0,
          drawing: str = "optimized", cut: str = "short-loops", weights: str = "") -> Patch:
    """Section 4: a control net through the certified map and the patch surface, writing nothing."""

def morph(VA: ArrayLike, FA: ArrayLike, VB: ArrayLike, FB: ArrayLike, frames: int = 10, normals: str = "frames",
          drawing: str = "optimized", cut: str = "short-loops", weights: str = "", fit_b: bool = False,
          threads: int = 2, landmarks: Optional[ArrayLike] = None, seams: str = "consistent", align: str = "auto",
          composed_iterations: int = 30, max_refinement_growth: float = 20.0) -> Morph:
    """Section 5: both maps, their exact overlay, the common refinement and frames, writing nothing."""
