"""Which way each triangle faces: consistent winding, closed parts outward, normals agreeing.

Users' files come wound inside-out, with a few faces flipped, or with normals that point one
way and windings the other. The renderer culls back faces of closed meshes and turns a
normal around on back faces of open ones, so winding and normals must agree and closed
parts must face out. Per connected part: neighbours are made to agree (the fewer faces
re-wound the better); a closed part is turned so its volume is positive; an open part with
the file's normals is wound to match them, a closed one has the file's normals turned to
match its (outward) winding.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from game.assets.meshops import Topology, unique1d


@dataclass
class Orientation:
    flip: np.ndarray  # (M,) bool: reverse this face's winding
    component: np.ndarray  # (M,) int: connected part through manifold edges
    closed: np.ndarray  # (K,) bool per component: watertight and orientable
    rewound: int  # faces re-wound to agree with their neighbours
    inverted: int  # closed components turned outward


def orient(positions: np.ndarray, faces: np.ndarray, topo: Topology) -> Orientation:
    """Flips that make every part consistently wound and every closed part face out."""
    from scipy.sparse import coo_matrix  # type: ignore[import-untyped]
    from scipy.sparse.csgraph import connected_components  # type: ignore[import-untyped]

    m = len(faces)
    a, b = topo.pairs[:, 0], topo.pairs[:, 1]
    flip = np.zeros(m, dtype=bool)
    orientable = np.ones(m, dtype=bool)
    rewound = 0
    if np.all(topo.agree):
        graph = coo_matrix((np.ones(len(a)), (a, b)), shape=(m, m))
        _, component = connected_components(graph, directed=False)
    else:
        # Double cover: node f is "f as wound", f + m is "f reversed". Agreeing neighbours
        # link same to same, disagreeing ones same to reversed; a part's two orientations
        # are then two components (one, if it cannot be oriented: a Moebius strip).
        ok = topo.agree
        rows = np.concatenate([a, a + m])
        cols = np.concatenate([np.where(ok, b, b + m), np.where(ok, b + m, b)])
        graph = coo_matrix((np.ones(len(rows)), (rows, cols)), shape=(2 * m, 2 * m))
        _, label = connected_components(graph, directed=False)
        keep, rev = label[:m], label[m:]
        orientable = keep != rev
        flip = orientable & (keep > rev)
        component = np.minimum(keep, rev)
        # Of a part's two orientations, take the one that re-winds fewer faces.
        size = np.bincount(component)
        flipped = np.bincount(component, weights=flip)
        flip ^= (2 * flipped > size)[component]
        rewound = int(flip.sum())
        _, component = unique1d(component, return_inverse=True)  # labels 0..k-1
    k = int(component.max(initial=-1)) + 1
    closed = np.bincount(component, weights=topo.rim | ~orientable, minlength=k) == 0
    inward = np.zeros(k, dtype=bool)
    solid = np.flatnonzero(closed[component])
    if len(solid):  # signed volume of each closed part (6x, from the origin)
        f = faces[solid]
        a, b, c = positions[f[:, 0]], positions[f[:, 1]], positions[f[:, 2]]
        volume = np.einsum("ij,ij->i", a, np.cross(b, c))
        volume = np.where(flip[solid], -volume, volume)
        inward = closed & (np.bincount(component[solid], weights=volume, minlength=k) < 0)
        flip ^= inward[component]
    return Orientation(flip, component, closed, rewound, int(inward.sum()))
