"""Geometry of a tactile array's taxel grid and its pressure model (pure numpy, no Drake).

A patch is described in its array frame K, in surface coordinates (u, v), metres:

* flat: the surface is K's x-y plane, z out of the surface; u = x, v = y.
* cylindrical: the surface is a cylinder of radius r about K's y axis (K's origin is the
  centre of curvature); the angle φ about +y is measured from +z towards +x, so the
  surface point at φ is ``(r sin φ, y, r cos φ)`` with outward normal
  ``(sin φ, 0, cos φ)``; u = r·(φ − φ_c) is the arc length from the patch's middle angle
  φ_c and v = y.

Taxels sit on a regular grid of pitch h: the image has ``rows`` along v and ``cols``
along u, row i at ``v_i = (i − (rows − 1)/2)·h`` and column j at
``u_j = (j − (cols − 1)/2)·h``; each taxel senses the h × h cell around its centre, so the
sensing area is ``|u| ≤ cols·h/2, |v| ≤ rows·h/2``.

Pressure model (our choice; App. C does not describe the sensing skin). A contact
counts when its point lies on the sensing area or less than one footprint σ beyond its
edge (the skin is continuous there: a load just off the last taxels still presses them;
in particular the fingertip's curved patch ends a twentieth of a millimetre short of the
barrel's palmar tangent line, exactly where a flat object resting on link 2 touches),
within ``max_surface_distance_m`` of the surface, and pushes into it. Its normal force f_n (the force's component along the
inward surface normal) is spread by the skin as a Gaussian footprint of standard
deviation σ centred on the contact. Each taxel's share is the exact integral of the
footprint over its cell (a product of two error-function differences), and its pressure
is ``f_n · share / h²``. Hence Σ pressure × h² = f_n when the footprint lies on the array
(a contact 3σ inside the edge loses < 0.3 %), the part of the footprint beyond the edge
is lost, and a contact further off the sensing area gives nothing.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.special import erf


class TaxelGrid:
    """Taxel positions, contact projection and pressure images for one array.

    ``config`` is a :class:`~hand_drake.sensors.tactile_array.TactileArrayConfig`.
    """

    def __init__(self, config):
        self.config = config
        h = config.pitch_m
        self.pitch_m = h
        self.shape = (config.rows, config.cols)
        self.u_centres_m = (np.arange(config.cols) - (config.cols - 1) / 2.0) * h
        self.v_centres_m = (np.arange(config.rows) - (config.rows - 1) / 2.0) * h
        self._u_edges_m = (np.arange(config.cols + 1) - config.cols / 2.0) * h
        self._v_edges_m = (np.arange(config.rows + 1) - config.rows / 2.0) * h
        self.half_width_u_m = config.cols * h / 2.0
        self.half_width_v_m = config.rows * h / 2.0
        self._erf_scale = 1.0 / (config.footprint_std_m * math.sqrt(2.0))

    @property
    def is_cylindrical(self) -> bool:
        return self.config.patch == "cylindrical"

    def surface_point_K(self, u_m, v_m) -> np.ndarray:
        """Points on the surface (m, in K) at surface coordinates u, v (arrays broadcast)."""
        u_m, v_m = np.broadcast_arrays(np.asarray(u_m, dtype=float), np.asarray(v_m, dtype=float))
        if not self.is_cylindrical:
            return np.stack([u_m, v_m, np.zeros_like(u_m)], axis=-1)
        r = self.config.radius_m
        phi = self.config.arc_center_rad + u_m / r
        return np.stack([r * np.sin(phi), v_m, r * np.cos(phi)], axis=-1)

    def taxel_positions_K(self) -> np.ndarray:
        """Taxel centres, shape (rows, cols, 3), m, expressed in K."""
        u, v = np.meshgrid(self.u_centres_m, self.v_centres_m)
        return self.surface_point_K(u, v)

    def taxel_normals_K(self) -> np.ndarray:
        """Outward unit normals at the taxel centres, shape (rows, cols, 3), in K."""
        if not self.is_cylindrical:
            normals = np.zeros(self.shape + (3,))
            normals[..., 2] = 1.0
            return normals
        return self.taxel_positions_K() * np.array([1.0, 0.0, 1.0]) / self.config.radius_m

    def project(self, p_KC):
        """Surface coordinates of points C given in K.

        Returns ``(u, v, height, n_K)``: u, v (m); height above the surface along its
        outward normal (m, negative inside); the outward unit normal at the projection.
        """
        p = np.atleast_2d(np.asarray(p_KC, dtype=float))
        if not self.is_cylindrical:
            normals = np.zeros_like(p)
            normals[:, 2] = 1.0
            return p[:, 0], p[:, 1], p[:, 2], normals
        phi = np.arctan2(p[:, 0], p[:, 2])
        rho = np.hypot(p[:, 0], p[:, 2])
        # Wrap the angle from the patch middle into (-π, π] so the arc length is unique.
        dphi = np.angle(np.exp(1j * (phi - self.config.arc_center_rad)))
        normals = np.stack([np.sin(phi), np.zeros_like(phi), np.cos(phi)], axis=-1)
        return self.config.radius_m * dphi, p[:, 1], rho - self.config.radius_m, normals

    def _cell_shares(self, centres, edges):
        """Share of a unit Gaussian footprint (per contact) in each cell, shape (n, cells)."""
        cdf = 0.5 * erf((edges[None, :] - centres[:, None]) * self._erf_scale)
        return np.diff(cdf, axis=1)

    def pressure_image_Pa(self, p_KC, f_K) -> np.ndarray:
        """Pressure image (rows, cols), Pa, from forces ``f_K`` (n, 3; N, in K) applied on
        the array's geometries at points ``p_KC`` (n, 3; m, in K)."""
        image = np.zeros(self.shape)
        p_KC = np.asarray(p_KC, dtype=float).reshape(-1, 3)
        f_K = np.asarray(f_K, dtype=float).reshape(-1, 3)
        if p_KC.shape[0] == 0:
            return image
        u, v, height, n_K = self.project(p_KC)
        # The skin is pressed when the force on it points into the surface.
        f_normal = -np.einsum("ij,ij->i", f_K, n_K)
        on_array = (
            (f_normal > 0.0)
            & (np.abs(height) <= self.config.max_surface_distance_m)
            & (np.abs(u) <= self.half_width_u_m + self.config.footprint_std_m)
            & (np.abs(v) <= self.half_width_v_m + self.config.footprint_std_m))
        if not np.any(on_array):
            return image
        shares_u = self._cell_shares(u[on_array], self._u_edges_m)
        shares_v = self._cell_shares(v[on_array], self._v_edges_m)
        image = np.einsum("n,ni,nj->ij", f_normal[on_array], shares_v, shares_u)
        return image / self.config.taxel_area_m2

    def normal_force_N(self, image_Pa) -> float:
        """Σ pressure × taxel area (N)."""
        return float(np.sum(image_Pa) * self.config.taxel_area_m2)

    def center_of_pressure_K(self, image_Pa) -> np.ndarray:
        """Centre of pressure on the surface, p_KoCp_K (m); zeros for an empty image.

        The pressure-weighted mean is taken in surface coordinates and mapped back onto
        the surface, so on a cylinder the point lies on the skin, not inside it.
        """
        total = float(np.sum(image_Pa))
        if total <= 0.0:
            return np.zeros(3)
        u_mean = float(np.sum(image_Pa.sum(axis=0) * self.u_centres_m)) / total
        v_mean = float(np.sum(image_Pa.sum(axis=1) * self.v_centres_m)) / total
        return self.surface_point_K(u_mean, v_mean)
