"""Spatial relations as vectorised predicates: which of the objects ``P`` stand in a relation to anchors ``A``.

    near(ix, P, A)        # (len(P),) bool: footprint gap to some anchor <= NEAR
    closest(ix, P, A)     # values to minimise, (len(P),) metres

Each predicate takes index arrays into a ``MapIndex`` and returns a boolean mask over ``P``
(an object is related when it is so to *any* anchor), or raises ``Unsupported`` naming what the
map lacks (no viewer, no facing direction).
"""

from __future__ import annotations

import math

import numpy as np

from ambinav.grounding.index import MapIndex

NEAR = 0.8  # m of free space between footprints that still counts as "next to"
FAR = 2.5
TOUCH = 0.15  # m: how far a supported object's bottom may sit from its support's top
FRONT_REACH = 3.0  # m: "in front of the whiteboard" stops somewhere
FIRST_ROW = 1.0  # m: things in front of an anchor this much farther than the nearest are behind those


class Unsupported(Exception):
    """The relation cannot be judged on this map (the message says why, one sentence)."""


def near(ix: MapIndex, P, A):
    """Within NEAR of an anchor that is also (about) the closest object of the anchor's kind.

    "The chair at the white table" in a dense room: the white table must be the chair's own
    table, not merely within reach of it.
    """
    return _near_matrix(ix, P, A).any(axis=1)


def _near_matrix(ix: MapIndex, P, A):
    """(p, a) True where P[i] is near A[j] (see ``near``)."""
    g = ix.gap(P, A)
    kinds = np.unique(ix.cat[A].astype(str))
    kin = ix.where(kinds)
    own = ix.gap(P, kin).min(axis=1) if len(kin) else np.full(len(P), np.inf)
    # a chair 0.06 m from its own table is not "at" the next table 0.25 m away: the slack for
    # another of the kind shrinks with how tight the own one is
    out = (g <= NEAR) & (g <= own[:, None] + np.minimum(0.2, 0.1 + own[:, None]))
    # a chair belongs to the table its front looks into, even when another stands as close
    owner = _front_owner(ix, P, tuple(kinds))
    mine = owner >= 0
    if mine.any():
        to_owner = np.full(len(P), np.inf)
        to_owner[mine] = _pair_gap(ix, P[mine], owner[mine])
        theirs = (owner[:, None] != A[None]) & (to_owner[:, None] < g - 0.02)
        out &= ~theirs
    return out


def _pair_gap(ix: MapIndex, P, Q):
    """(k,) gaps between P[i] and Q[i]."""
    if ix._gap_all is not None:
        return ix._gap_all[P, Q]
    return np.array([ix.gap(P[i:i + 1], Q[i:i + 1])[0, 0] for i in range(len(P))])


OWN_REACH = 0.6  # m: a front looking into one of the kind within this is that one's (a chair at a table)


def _front_owner(ix: MapIndex, P, kinds: tuple[str, ...]):
    """(p,) the object of ``kinds`` that each of P's front looks into within OWN_REACH, -1 for
    none or no front (computed once per map and kind)."""
    key = ("front_owner", kinds)
    if key not in ix.memo:
        hit = np.full(ix.n, -1)
        F, K = np.flatnonzero(~np.isnan(ix.front)), ix.where(list(kinds))
        if len(F) and len(K):
            close = ix.gap(F, K) <= OWN_REACH
            k, j = np.nonzero(close)
            if len(k):
                u = np.stack([np.cos(ix.front[F[k]]), np.sin(ix.front[F[k]])], axis=-1)
                t = np.full(close.shape, np.inf)
                t[k, j] = _ray_boxes(ix, ix.xy[F[k]], u, K[j])
                best = t.argmin(axis=1)
                ok = t[np.arange(len(F)), best] <= OWN_REACH + ix.half[F].max(axis=1)
                hit[F[ok]] = K[best[ok]]
        ix.memo[key] = hit
    return ix.memo[key][P]


def wall_gap(ix: MapIndex, P):
    """(p,) free distance (m) from each of P's footprint to the nearest edge of the room's outline."""
    c = ix.room_corners()
    a, b = c, np.roll(c, -1, axis=0)  # edges a[k] -> b[k]
    ab = b - a
    t = ((ix.xy[P][:, None] - a[None]) * ab[None]).sum(-1) / np.maximum((ab ** 2).sum(-1), 1e-9)[None]
    foot = a[None] + np.clip(t, 0, 1)[..., None] * ab[None]
    d = np.hypot(*(ix.xy[P][:, None] - foot).transpose(2, 0, 1)).min(axis=1)
    return np.maximum(d - ix.radius[P], 0.0)


def far(ix: MapIndex, P, A):
    g = ix.gap(P, A)
    g[np.isinf(g)] = -1
    return (g >= FAR).all(axis=1) if len(A) else np.ones(len(P), bool)


def distance(ix: MapIndex, P, A):
    """Smallest gap from each of P to the anchors (m), for closest/farthest/ordinals."""
    g = ix.gap(P, A)
    return g.min(axis=1) if len(A) else np.full(len(P), np.inf)


def _inside(ix: MapIndex, P, A, margin: float):
    local = ix.to_local(ix.xy[P], A)
    half = np.maximum(ix.half[A], 0.25 * (~ix.has_size[A])[:, None])[None]
    return np.all(np.abs(local) <= half + margin, axis=-1)  # (p, a)


def on(ix: MapIndex, P, A):
    return _on_matrix(ix, P, A).any(axis=1)


def _on_matrix(ix: MapIndex, P, A):
    """(p, a) True where P[i] rests on A[j]."""
    if ix.flat:
        raise Unsupported("the map has no heights, so I cannot tell what is on what")
    inside = _inside(ix, P, A, 0.05)
    # resting on it: off the anchor's floor, not floating above its top (a cushion on a sofa's seat)
    bp = ix.bottom[P][:, None]
    # (a thin board - a wall shelf - has no floor to rest beside: half its thickness will do)
    lift = np.minimum(0.1, np.where(ix.has_size[A], ix.size[A, 2] / 2, 0.1))
    # a rug or a mat lies on the floor: what stands on it may be mapped from the floor up
    lift = np.where(ix.has_size[A] & (ix.size[A, 2] <= 0.05), -TOUCH, lift)
    touching = (bp >= ix.bottom[A][None] + lift[None]) & (bp <= ix.top[A][None] + TOUCH) & \
        (ix.center[P, 2][:, None] > ix.center[A, 2][None])
    out = inside & touching
    out[P[:, None] == A[None]] = False
    if out.any():
        # resting on the surface right beneath it: a cup on the counter under a shelf is not on the
        # shelf, a bowl on the floor under a table not on the table
        rest = _resting_surface(ix, P)
        out &= ~np.isfinite(rest)[:, None] | (ix.top[A][None] >= rest[:, None] - TOUCH)
    return out


def _resting_surface(ix: MapIndex, P):
    """(p,) height of the highest top that each of P rests on (within TOUCH of its bottom), -inf
    where none does (an object in a bookshelf's compartment); the floor counts at height 0."""
    every = np.arange(ix.n)
    bp = ix.bottom[P][:, None]
    under = _inside(ix, P, every, 0.05) & (np.abs(ix.top[every][None] - bp) <= TOUCH) & ix.has_size[every][None]
    under[P[:, None] == every[None]] = False
    top = np.where(under, ix.top[every][None], -np.inf).max(axis=1)
    return np.where(np.isfinite(top), top, np.where(ix.bottom[P] <= TOUCH, 0.0, -np.inf))


def supports(ix: MapIndex, P, A):
    """P has one of A on it (the inverse of ``on``)."""
    return _on_matrix(ix, A, P).any(axis=0) if len(A) else np.zeros(len(P), bool)


def with_(ix: MapIndex, P, A):
    """'the table with the laptop': something of A on it, or right by it."""
    out = ix.gap(P, A).min(axis=1) <= 0.3 if len(A) else np.zeros(len(P), bool)
    if not ix.flat:
        out |= supports(ix, P, A)
    return out


def inside(ix: MapIndex, P, A):
    return (_inside(ix, P, A, 0.0) & (ix.center[P, 2][:, None] >= ix.bottom[A][None] - 0.05)
            & (ix.center[P, 2][:, None] <= ix.top[A][None] + 0.05)).any(axis=1) | on(ix, P, A) \
        if not ix.flat else _inside(ix, P, A, 0.0).any(axis=1)


def _under_matrix(ix: MapIndex, P, A):
    """(p, a) True where P[i] is under A[j]: below its bottom, or - a table's or bench's box
    reaches the floor on its legs - within its footprint and well below its top surface."""
    # a window or a whiteboard is a thin slab on the wall: "under the window" reaches into the room
    thin = (ix.half[A].min(axis=1) < 0.1) & ix.has_size[A]
    inside = _inside(ix, P, A, 0.1) | (_inside(ix, P, A, 0.8) & thin[None])
    below_box = (ix.top[P][:, None] <= ix.bottom[A][None] + 0.1) & (ix.center[P, 2][:, None] < ix.center[A, 2][None])
    below_top = (ix.top[P][:, None] <= ix.top[A][None] - 0.1) & (ix.bottom[P][:, None] < ix.bottom[A][None] + 0.1) \
        & (ix.size[A, 2][None] >= 0.4)
    out = inside & (below_box | below_top)
    out[P[:, None] == A[None]] = False
    return out


def under(ix: MapIndex, P, A):
    if ix.flat:
        raise Unsupported("the map has no heights, so I cannot tell what is under what")
    # "the bench under the laptop": what it rests on is under it too
    return _under_matrix(ix, P, A).any(axis=1) | supports(ix, P, A)


def above(ix: MapIndex, P, A):
    if ix.flat:
        raise Unsupported("the map has no heights, so I cannot tell what is above what")
    out = _inside(ix, P, A, 0.3) & (ix.bottom[P][:, None] >= ix.top[A][None] - TOUCH)
    out[P[:, None] == A[None]] = False
    return out.any(axis=1) | _under_matrix(ix, A, P).any(axis=0)


def below(ix: MapIndex, P, A):
    if ix.flat:
        raise Unsupported("the map has no heights, so I cannot tell what is below what")
    out = _inside(ix, P, A, 0.3) & (ix.top[P][:, None] <= ix.bottom[A][None] + TOUCH)
    out[P[:, None] == A[None]] = False
    return out.any(axis=1) | _under_matrix(ix, P, A).any(axis=1)


def _front_cone(ix: MapIndex, P, A, sign: float):
    """P in front of (sign +1) or behind (-1) anchors with a known front, per anchor ``(p, a)``."""
    local = ix.to_local(ix.xy[P], A, use_front=True)
    # with no box yaw the facing direction is the box axis; the extents follow it
    depth = np.where(np.isnan(ix.front[A]), ix.half[A, 0], _extent_along(ix, A))
    fwd = sign * local[..., 0] - depth[None]
    lat = np.abs(local[..., 1]) - _extent_across(ix, A)[None]
    return (fwd > -0.05) & (fwd <= FRONT_REACH) & (lat <= 0.5)


def _extent_along(ix: MapIndex, A):
    d = ix.front[A] - ix.yaw[A]
    return np.abs(np.cos(d)) * ix.half[A, 0] + np.abs(np.sin(d)) * ix.half[A, 1]


def _extent_across(ix: MapIndex, A):
    d = np.where(np.isnan(ix.front[A]), 0.0, ix.front[A] - ix.yaw[A])
    return np.abs(np.sin(d)) * ix.half[A, 0] + np.abs(np.cos(d)) * ix.half[A, 1]


def _viewer_depth(ix: MapIndex, P, A, sign: float):
    """P between the viewer and A (sign +1, 'in front of') or beyond A (-1), per anchor ``(p, a)``.

    The anchor's footprint is measured along and across the line of sight: a long workbench seen
    side on is shallow, so a stool just past it is behind it.
    """
    fp, lp, fa = _sight_frame(ix, P, A)
    deep, wide = _sight_extents(ix, A)
    ahead = sign * (fa[None] - fp) > 0.1 + 0.5 * deep[None]
    ahead |= _on_sight_ray(ix, P, A, sign)
    aligned = np.abs(lp) <= np.maximum(0.5, wide[None] + 0.2)
    reach = FRONT_REACH + deep[None] + ix.half[P].min(axis=1)[:, None]
    return ahead & aligned & (np.abs(fa[None] - fp) <= reach)


def _on_sight_ray(ix: MapIndex, P, A, sign: float):
    """(p, a) True where the viewer's line of sight through P meets A's footprint (grown by P's
    half size) past P (sign +1) or before it (-1): a stool at the end of a long bench seen at an
    angle is in front of it, though its centre is little nearer than the bench's centre."""
    v = np.array([ix.viewpoint.x, ix.viewpoint.y])
    rp = ix.xy[P] - v
    dp = np.maximum(np.hypot(rp[:, 0], rp[:, 1]), 1e-6)
    u = rp / dp[:, None]
    c, s = np.cos(ix.yaw[A]), np.sin(ix.yaw[A])  # (a,)
    d = v - ix.xy[A]  # (a, 2)
    lo = np.stack([c * d[:, 0] + s * d[:, 1], -s * d[:, 0] + c * d[:, 1]], axis=-1)[None]  # (1, a, 2)
    du = np.stack([c[None] * u[:, :1] + s[None] * u[:, 1:], -s[None] * u[:, :1] + c[None] * u[:, 1:]], axis=-1)
    du = np.where(np.abs(du) < 1e-9, 1e-9, du)  # (p, a, 2)
    h = ix.half[A][None] + ix.half[P].min(axis=1)[:, None, None]
    t1, t2 = (-h - lo) / du, (h - lo) / du
    t_in, t_out = np.minimum(t1, t2).max(axis=-1), np.maximum(t1, t2).min(axis=-1)
    hit = t_out >= np.maximum(t_in, 0.0)
    r = ix.half[P].min(axis=1)[:, None]
    if sign > 0:  # P before A's near face
        return hit & (t_in >= dp[:, None] - r)
    return hit & (t_out <= dp[:, None] + r)  # P past A's far face


def _sight_frame(ix: MapIndex, P, A):
    """Each of P along and across the viewer's line of sight to each anchor: ``(p, a)`` metres
    along, ``(p, a)`` across, and ``(a,)`` the anchors' own distances - as seen turned towards the
    anchor, so an anchor behind the robot has its far side farther away, not nearer."""
    v = np.array([ix.viewpoint.x, ix.viewpoint.y])
    d = ix.xy[A] - v
    dist = np.maximum(np.hypot(d[:, 0], d[:, 1]), 1e-6)
    u = d / dist[:, None]  # (a, 2)
    rp = ix.xy[P] - v  # (p, 2)
    along = rp @ u.T
    across = rp[:, :1] * u[None, :, 1] - rp[:, 1:] * u[None, :, 0]
    return along, across, dist


def sideways(ix: MapIndex, P, A):
    """(p,) True where P[i] is more beside than before or behind some anchor, as the viewer sees
    it turned towards the anchor ("left of the red chair": the one along its row, not the one in
    the row behind whose bearing is also a little to the left)."""
    if ix.viewpoint is None or not len(A):
        return np.ones(len(P), bool)
    along, across, dist = _sight_frame(ix, P, A)
    return (np.abs(across) >= np.abs(along - dist[None])).any(axis=1)


def _sight_extents(ix: MapIndex, A):
    """(a,), (a,): half extents of A's footprints along and across the viewer's line of sight to them."""
    d = ix.xy[A] - (ix.viewpoint.x, ix.viewpoint.y)
    sight = np.arctan2(d[:, 1], d[:, 0]) - ix.yaw[A]
    c, s = np.abs(np.cos(sight)), np.abs(np.sin(sight))
    hx, hy = ix.half[A, 0], ix.half[A, 1]
    return c * hx + s * hy, s * hx + c * hy


def _depth_rel(ix: MapIndex, P, A, sign: float):
    has_front = ~np.isnan(ix.front[A])
    if not has_front.all() and ix.viewpoint is None:
        raise Unsupported("I do not know which way it faces or where you look from")
    out = np.zeros((len(P), len(A)), bool)
    if has_front.any():
        out[:, has_front] = _front_cone(ix, P, A[has_front], sign)
    if (~has_front).any():
        out[:, ~has_front] = _viewer_depth(ix, P, A[~has_front], sign)
    out[P[:, None] == A[None]] = False
    if not out.any() and has_front.any() and ix.viewpoint is not None:
        # nothing behind the chair's own back: then behind it as the speaker sees it
        out = _viewer_depth(ix, P, A, sign)
        out[P[:, None] == A[None]] = False
    return out.any(axis=1)


def front_of(ix: MapIndex, P, A):
    """In front of A; of several at different depths, the first row ("the stool in front of the monitor")."""
    out = _depth_rel(ix, P, A, +1.0)
    if out.sum() > 1:
        d = distance(ix, P, A)
        out &= d <= d[out].min() + FIRST_ROW
    return out


def behind(ix: MapIndex, P, A):
    return _depth_rel(ix, P, A, -1.0)


def _side_matrix(ix: MapIndex, P, A, sign: float):
    """(p, a) True where P[i] is left (sign +1) or right (-1) of A[j]."""
    if ix.viewpoint is not None:
        # an anchor ahead: as seen turned towards it (bearings apart, wrapped: a table just past
        # 90 degrees is left of a door just before it); one behind: by the robot's own sides
        bp, ba = ix.bearing(P), ix.bearing(A)
        d = (bp[:, None] - ba[None] + np.pi) % (2 * np.pi) - np.pi
        fp, fa = ix.side_bearing(P), ix.side_bearing(A)
        d = np.where(np.abs(ba)[None] <= np.pi / 2, d, fp[:, None] - fa[None])
        out = sign * d > 0.03
    else:
        if np.isnan(ix.front[A]).all():
            raise Unsupported("there is no viewpoint, so I do not know what is left or right")
        ok = ~np.isnan(ix.front[A])
        local = ix.to_local(ix.xy[P], A[ok], use_front=True)
        out = np.zeros((len(P), len(A)), bool)
        out[:, ok] = sign * local[..., 1] > 0.1
    out[P[:, None] == A[None]] = False
    return out


def _side(ix: MapIndex, P, A, sign: float):
    return _side_matrix(ix, P, A, sign).any(axis=1)


def left_of(ix: MapIndex, P, A):
    return _side(ix, P, A, +1.0)


def right_of(ix: MapIndex, P, A):
    return _side(ix, P, A, -1.0)


def left_side_of(ix: MapIndex, P, A):
    """'On the left side of the table': by it, on its left (not anywhere left of it in the room)."""
    return _side_by(ix, P, A, +1.0)


def right_side_of(ix: MapIndex, P, A):
    return _side_by(ix, P, A, -1.0)


def _side_by(ix: MapIndex, P, A, sign: float):
    """Left (right) of an anchor and by it; with nothing by it, left (right) of it at all."""
    side = _side_matrix(ix, P, A, sign)
    by = _not_at_the_head(ix, P, A, side & _near_matrix(ix, P, A), lengthwise=True).any(axis=1)
    return by if by.any() else side.any(axis=1)


def _not_at_the_head(ix: MapIndex, P, A, ok: np.ndarray, lengthwise: bool) -> np.ndarray:
    """``ok (p, a)`` without what sits at an elongated anchor's ends when the side said is a long one.

    "The chairs along the left side of the table", "on the far side of it": the side chairs, not the
    head chair at its end, which also lies that way of the centre. A side is a long one when the
    viewer looks along the table (``lengthwise``: left and right) or across it (far and near).
    Anchors none of whose side objects qualify keep their head ones.
    """
    if ix.viewpoint is None or not ok.any():
        return ok
    u, v, hl, hw = _along(ix, P, A)
    head = (u > hl) & (v < hw) & (hl > 1.3 * hw)  # (p, a) beyond a short end
    axis = ix.yaw[A] + np.where(ix.size[A, 1] > ix.size[A, 0], np.pi / 2, 0.0)  # (a,) long axis
    sight = np.arctan2(ix.xy[A, 1] - ix.viewpoint.y, ix.xy[A, 0] - ix.viewpoint.x)
    looks_along = np.abs(np.cos(axis - sight)) > math.cos(math.radians(45))
    long_side = looks_along if lengthwise else ~looks_along
    keep = ok & ~head
    use = long_side & keep.any(axis=0)  # (a,) anchors whose named side has side objects
    return np.where(use[None], keep, ok)


FACING_DEG = 35.0  # the anchor's centre this far off an object's front still counts as faced
FURNITURE_M2 = 0.3  # footprint from which a thing blocks a view or stops a front's ray
FACING_REACH = 3.0  # m: how far a front's ray looks for what it meets


def facing(ix: MapIndex, P, A, away: bool = False, strict: bool = False):
    """P turned towards (or away from) some anchor: the anchor's centre within FACING_DEG of P's
    front with no furniture in between, or the anchor is the first furniture P's front runs into
    (a chair at a long table faces it wherever along it it sits). ``strict`` (for what the robot
    says itself) also wants the anchor within its apparent span of the front, give or take 15 degrees."""
    f = ix.front[P]
    known = ~np.isnan(f)
    if not known.any():
        raise Unsupported("the map does not say which way the objects face")
    d = ix.xy[A][None] - ix.xy[P][:, None]  # (p, a, 2)
    dist = np.maximum(np.hypot(d[..., 0], d[..., 1]), 1e-6)
    f = np.nan_to_num(f) + (np.pi if away else 0.0)
    u = np.stack([np.cos(f), np.sin(f)], axis=-1)  # (p, 2) the direction looked in
    c = (d[..., 0] * u[:, None, 0] + d[..., 1] * u[:, None, 1]) / dist  # cos of the bearing off the front
    ok = c > np.cos(np.radians(FACING_DEG))
    if ok.any():
        pi, ai = np.nonzero(ok)
        ok[pi, ai] = ~_blocked(ix, P[pi], A[ai])
    if not away:  # what a front's ray meets first is what it faces
        ok |= _first_hit(ix, P)[:, None] == A[None]
    if strict:
        span = np.arctan2(ix.half[A].max(axis=1)[None], dist)
        ok &= c > np.cos(np.minimum(span + np.radians(15), np.radians(50)))
    ok &= known[:, None]
    ok[P[:, None] == A[None]] = False
    return ok.any(axis=1)


def _ray_boxes(ix: MapIndex, Q, U, B):
    """Entry distance of rays from ``Q (k, 2)`` along unit ``U (k, 2)`` into the footprints of
    ``B (k,)``, pairwise: ``(k,)`` metres, inf where a ray misses (slab test in the box's frame;
    0 when it starts inside)."""
    c, s = np.cos(ix.yaw[B]), np.sin(ix.yaw[B])
    d = Q - ix.xy[B]
    lo = np.stack([c * d[:, 0] + s * d[:, 1], -s * d[:, 0] + c * d[:, 1]], axis=-1)
    du = np.stack([c * U[:, 0] + s * U[:, 1], -s * U[:, 0] + c * U[:, 1]], axis=-1)
    du = np.where(np.abs(du) < 1e-9, 1e-9, du)
    h = ix.half[B]
    t1, t2 = (-h - lo) / du, (h - lo) / du
    t_in = np.maximum(np.minimum(t1, t2).max(axis=-1), 0.0)
    t_out = np.maximum(t1, t2).min(axis=-1)
    return np.where(t_out >= t_in, t_in, np.inf)


def _furniture(ix: MapIndex):
    key = "furniture"
    if key not in ix.memo:
        ix.memo[key] = np.flatnonzero(ix.has_size & (ix.size[:, 0] * ix.size[:, 1] >= FURNITURE_M2)
                                       & (ix.size[:, 2] >= 0.1))  # a rug stops no view
    return ix.memo[key]


def _blocked(ix: MapIndex, P, A):
    """(k,) True where furniture hides A[i] from P[i] (see ``_blocked_now``); remembered per pair."""
    if ix.n > 2000:
        return _blocked_now(ix, P, A)
    memo = ix.memo.get("blocked")
    if memo is None:
        memo = ix.memo["blocked"] = np.full((ix.n, ix.n), -1, np.int8)
    got = memo[P, A]
    todo = got < 0
    if todo.any():
        got[todo] = _blocked_now(ix, P[todo], A[todo])
        memo[P[todo], A[todo]] = got[todo]
    return got.astype(bool)


def _blocked_now(ix: MapIndex, P, A):
    """(k,) True where furniture other than P[i] and A[i], no lower than A[i], stands on the line
    between their centres (a table hides a coffee table, not the bookshelf beyond it)."""
    B = _furniture(ix)
    out = np.zeros(len(P), bool)
    if not len(B) or not len(P):
        return out
    d = ix.xy[A] - ix.xy[P]
    L = np.maximum(np.hypot(d[:, 0], d[:, 1]), 1e-6)
    # only furniture within the circle round the segment can cross it
    mid = (ix.xy[A] + ix.xy[P]) / 2
    reach = np.hypot(*(ix.xy[B][None] - mid[:, None]).transpose(2, 0, 1)) <= L[:, None] / 2 + ix.half[B].sum(axis=1)[None]
    reach &= (B[None] != P[:, None]) & (B[None] != A[:, None]) & (ix.top[B][None] >= ix.top[A][:, None] - 0.05)
    k, j = np.nonzero(reach)
    if len(k):
        t = _ray_boxes(ix, ix.xy[P[k]], d[k] / L[k, None], B[j])
        np.logical_or.at(out, k, t < 0.95 * L[k])
    return out


def _first_hit(ix: MapIndex, P):
    """(p,) the first furniture the ray along each of P's front meets within FACING_REACH, -1 for
    none (computed once per map for every object with a front)."""
    if "first_hit" not in ix.memo:
        hit = np.full(ix.n, -1)
        F, B = np.flatnonzero(~np.isnan(ix.front)), _furniture(ix)
        if len(F) and len(B):
            near_ = np.hypot(*(ix.xy[B][None] - ix.xy[F][:, None]).transpose(2, 0, 1)) \
                <= FACING_REACH + ix.half[B].sum(axis=1)[None]
            near_ &= B[None] != F[:, None]
            k, j = np.nonzero(near_)
            u = np.stack([np.cos(ix.front[F[k]]), np.sin(ix.front[F[k]])], axis=-1)
            t = np.full(near_.shape, np.inf)
            t[k, j] = _ray_boxes(ix, ix.xy[F[k]], u, B[j])
            best = t.argmin(axis=1)
            ok = t[np.arange(len(F)), best] <= FACING_REACH
            hit[F[ok]] = B[best[ok]]
        ix.memo["first_hit"] = hit
    return ix.memo["first_hit"][P]


def facing_point(ix: MapIndex, P, xy: np.ndarray, away: bool = False):
    """P turned towards (or away from) the point ``xy (2,)``, e.g. the viewer, by their fronts."""
    f = ix.front[P]
    known = ~np.isnan(f)
    if not known.any():
        raise Unsupported("the map does not say which way the objects face")
    d = xy[None] - ix.xy[P]
    c = np.cos(np.arctan2(d[:, 1], d[:, 0]) - np.nan_to_num(f))
    return known & ((c < -np.cos(np.radians(50))) if away else (c > np.cos(np.radians(50))))


def facing_away(ix: MapIndex, P, A):
    return facing(ix, P, A, away=True)


def opposite(ix: MapIndex, P, A):
    """Across from A: in front of A when it faces somewhere, else facing it from a distance."""
    try:
        out = front_of(ix, P, A) & (ix.gap(P, A).min(axis=1) >= 0.8)
    except Unsupported:
        out = np.zeros(len(P), bool)
    if not out.any():
        try:
            out = facing(ix, P, A) & (ix.gap(P, A).min(axis=1) >= 0.5)
        except Unsupported:
            out = far(ix, P, A)
    return out


def _along(ix: MapIndex, P, A):
    """Coordinates of P along (u) and across (v) each anchor's long axis, and its half extents."""
    local = ix.to_local(ix.xy[P], A)  # x along yaw
    swap = ix.size[A, 1] > ix.size[A, 0]
    u = np.where(swap[None], local[..., 1], local[..., 0])
    v = np.where(swap[None], local[..., 0], local[..., 1])
    hl = np.where(swap, ix.half[A, 1], ix.half[A, 0])[None]
    hw = np.where(swap, ix.half[A, 0], ix.half[A, 1])[None]
    return np.abs(u), np.abs(v), hl, hw


def end_of(ix: MapIndex, P, A):
    """At the head or foot (beyond a short side) of an elongated anchor; with nothing there, the
    outermost of those along it ("the stool at the end of the counter", stools in a row along it)."""
    u, v, hl, hw = _along(ix, P, A)
    g = ix.gap(P, A)
    out = ((u >= hl - 0.05) & (v <= hw + 0.1) & (g <= NEAR)).any(axis=1)
    if out.any() or len(P) < 3:
        return out
    by = g <= NEAR  # (p, a): along this anchor
    reach = np.where(by, u, -np.inf).max(axis=0)  # (a,) the outermost along each anchor
    return (by & (u >= reach[None] - 0.3) & (reach[None] > 0)).any(axis=1)


def edge_of(ix: MapIndex, P, A):
    """Toward the outer ends of an anchor: beyond a short side or along it near the end."""
    u, v, hl, hw = _along(ix, P, A)
    g = ix.gap(P, A)
    return ((u >= hl - np.minimum(0.6, hl / 2)) & (g <= NEAR)).any(axis=1)


def corner_of(ix: MapIndex, P, A):
    """By a corner of an anchor's footprint: toward an end and toward a long side.

    A book lying on a table's corner sits inside the top, so the side counts from a quarter of
    a metre in (at most half the width), not from the edge itself.
    """
    u, v, hl, hw = _along(ix, P, A)
    g = ix.gap(P, A)
    return ((u >= hl - np.minimum(0.6, hl / 2)) & (v >= hw - np.minimum(0.25, hw / 2)) & (g <= NEAR)).any(axis=1)


def side_of(ix: MapIndex, P, A):
    """Along a long side of an anchor (not at its ends)."""
    u, v, hl, hw = _along(ix, P, A)
    g = ix.gap(P, A)
    return ((u < hl - 0.05) & (v >= hw - 0.05) & (g <= NEAR)).any(axis=1)


def far_end_of(ix: MapIndex, P, A):
    ends = end_of(ix, P, A)
    if ix.viewpoint is None or not ends.any():
        return ends
    vd = ix.viewer_dist(P)
    va = ix.viewer_dist(A).min()
    return ends & (vd > va)


def near_end_of(ix: MapIndex, P, A):
    """'At the near end of the table': at an end, the one on the speaker's side."""
    ends = end_of(ix, P, A)
    if ix.viewpoint is None or not ends.any():
        return ends
    return ends & (ix.viewer_dist(P) < ix.viewer_dist(A).min())


def between(ix: MapIndex, P, A, B):
    """P lies between some a in A and some b in B (a != b): projects inside the segment, close to it."""
    if len(A) == 0 or len(B) == 0:
        return np.zeros(len(P), bool)
    pa, pb = ix.xy[A], ix.xy[B]
    seg = pb[None] - pa[:, None]  # (a, b, 2)
    L2 = np.maximum((seg ** 2).sum(-1), 1e-9)
    rel = ix.xy[P][:, None, None] - pa[None, :, None]  # (p, a, 1, 2)
    t = (rel * seg[None]).sum(-1) / L2[None]  # (p, a, b)
    perp = np.abs(rel[..., 0] * seg[None, ..., 1] - rel[..., 1] * seg[None, ..., 0]) / np.sqrt(L2)[None]
    ok = (t > 0.05) & (t < 0.95) & (perp <= np.minimum(1.0, 0.35 * np.sqrt(L2))[None] + ix.radius[P][:, None, None])
    ok &= (A[:, None] != B[None])[None]
    ok &= (P[:, None, None] != A[None, :, None]) & (P[:, None, None] != B[None, None, :])
    return ok.any(axis=(1, 2))


def _across(ix: MapIndex, P, A, sign: float):
    """By A and beyond it as the viewer sees it (sign +1, 'the far side of') or before it (-1)."""
    if ix.viewpoint is None:
        raise Unsupported("there is no viewpoint, so I do not know which side of it is the far one")
    fp, _, fa = _sight_frame(ix, P, A)
    by = ix.gap(P, A) <= 2 * NEAR
    return _not_at_the_head(ix, P, A, by & (sign * (fp - fa[None]) > 0.1), lengthwise=False).any(axis=1)


def far_side_of(ix: MapIndex, P, A):
    return _across(ix, P, A, +1.0)


def near_side_of(ix: MapIndex, P, A):
    return _across(ix, P, A, -1.0)


PREDICATES = {
    "near": near, "far": far, "on": on, "supports": supports, "with": with_, "in": inside,
    "under": under, "above": above, "below": below, "front_of": front_of, "behind": behind,
    "left_of": left_of, "right_of": right_of, "left_side_of": left_side_of, "right_side_of": right_side_of,
    "facing": facing, "facing_away": facing_away,
    "opposite": opposite, "end_of": end_of, "edge_of": edge_of, "corner_of": corner_of,
    "side_of": side_of, "far_end_of": far_end_of, "near_end_of": near_end_of, "far_side_of": far_side_of, "near_side_of": near_side_of,
}
