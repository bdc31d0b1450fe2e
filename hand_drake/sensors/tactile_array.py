"""A tactile array: pressure image, normal force, contact flag and centre of pressure.

App. C ("Sensors"): the UPenn Hand carries taxel arrays on the palm (630 at 2.5 mm), on
the inner surface of each joint-one link (72 at 2.5 mm) and on each fingertip (165 at
1.25 mm on the 6 mm tip radius + 54 at 2.5 mm). They are secondary sensors, read by the
VAXstation supervisor (28 ms, App. C) for planning: reach stops when the palm array
senses contact (ch. 5), and the closure test needs the contact locations (ch. 5).

:class:`TactileArrayConfig` describes one array (frame, grid, patch shape, the geometries
it senses, its pressure model); :class:`TactileArray` is the Drake system. The grid
layout and the pressure model are documented in :mod:`hand_drake.sensors.taxel_grid`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform, RollPitchYaw
from pydrake.systems.framework import LeafSystem

from hand_drake.errors import InputError, require_finite_in_range
from hand_drake.params.rates import MachineClock, Rates
from hand_drake.sensors._validation import finite_triple, names_tuple, positive_float, positive_int, require_name
from hand_drake.sensors.attachment import attach
from hand_drake.sensors.contact_forces import ContactDigest, geometry_id_values
from hand_drake.sensors.imperfections import TaxelImperfection
from hand_drake.sensors.taxel_grid import TaxelGrid
from hand_drake.units import MM

PATCHES = ("flat", "cylindrical")


@dataclass(frozen=True)
class TactileArrayConfig:
    """One taxel array (see :mod:`hand_drake.sensors.taxel_grid` for the layout).

    Frame K is the plant frame ``frame_name`` moved by the offset. Flat patch: K at the
    array centre on the surface, z out of the surface. Cylindrical patch: K at the centre
    of curvature, cylinder axis = K's y, angle φ about +y from +z towards +x.
    """

    name: str  # system name, e.g. "hand_palm_tactile"
    frame_name: str  # the plant frame K the array is drawn in (plain, or "model::frame")
    rows: int  # taxels along K's y (v)
    cols: int  # taxels along K's x (flat) or around the cylinder (cylindrical) (u)
    pitch_m: float  # taxel spacing, m (App. C: 2.5 mm, or 1.25 mm on the tip radius)
    # Collision geometries whose contacts the array senses: names (plain or
    # "model::geometry") and/or bodies whose every collision geometry is sensed.
    geometry_names: tuple = ()
    body_names: tuple = ()
    patch: str = "flat"  # "flat" or "cylindrical"
    radius_m: float | None = None  # cylindrical only: radius of the skin, m (App. C: 6 mm tip)
    arc_center_rad: float = math.pi / 2  # cylindrical only: φ of the middle column, rad
    # Pose of the array frame K in the named frame F, as a translation (m) and roll-pitch-
    # yaw angles (rad); zero puts K at F. Lets two patches share one model frame.
    offset_xyz_m: tuple = (0.0, 0.0, 0.0)
    offset_rpy_rad: tuple = (0.0, 0.0, 0.0)
    # Choice: σ of the Gaussian footprint by which the skin spreads a contact, m; None
    # means half a pitch, enough for the centre of pressure to resolve within a taxel.
    footprint_std_m: float | None = None
    # Choice: a contact point farther than this from the surface (m) is not on the skin
    # (it is on another face of the sensed geometry).
    max_surface_distance_m: float = 2.0 * MM
    # Choice: contact is "detected" when the sensed normal force reaches this, N.
    contact_threshold_N: float = 0.1

    def __post_init__(self):
        set_ = object.__setattr__
        require_name("tactile array name", self.name)
        field = self.name
        require_name(f"{field}.frame_name", self.frame_name)
        set_(self, "rows", positive_int(f"{field}.rows", self.rows))
        set_(self, "cols", positive_int(f"{field}.cols", self.cols))
        pitch = positive_float(f"{field}.pitch_m", self.pitch_m, "m")
        set_(self, "pitch_m", pitch)
        set_(self, "geometry_names", names_tuple(f"{field}.geometry_names", self.geometry_names))
        set_(self, "body_names", names_tuple(f"{field}.body_names", self.body_names))
        for offset in ("offset_xyz_m", "offset_rpy_rad"):
            set_(self, offset, finite_triple(f"{field}.{offset}", getattr(self, offset)))
        if self.patch not in PATCHES:
            raise InputError(f"{field}.patch must be one of {', '.join(PATCHES)}, got {self.patch!r}")
        if self.patch == "cylindrical":
            if self.radius_m is None:
                raise InputError(f"{field}.radius_m is required for a cylindrical patch (m, > 0)")
            radius = positive_float(f"{field}.radius_m", self.radius_m, "m")
            set_(self, "radius_m", radius)
            arc_rad = self.cols * pitch / radius
            if arc_rad > 2.0 * math.pi:
                raise InputError(
                    f"{field}: {self.cols} columns at {pitch:g} m span {arc_rad:.3g} rad around a "
                    f"{radius:g} m radius; at most 2π fit")
            set_(self, "arc_center_rad", require_finite_in_range(
                f"{field}.arc_center_rad", self.arc_center_rad, -2 * math.pi, 2 * math.pi, unit="rad"))
        elif self.radius_m is not None:
            raise InputError(f"{field}.radius_m applies to cylindrical patches only; leave it None for a flat one")
        set_(self, "footprint_std_m", 0.5 * pitch if self.footprint_std_m is None
             else positive_float(f"{field}.footprint_std_m", self.footprint_std_m, "m"))
        set_(self, "max_surface_distance_m",
             positive_float(f"{field}.max_surface_distance_m", self.max_surface_distance_m, "m"))
        set_(self, "contact_threshold_N", require_finite_in_range(
            f"{field}.contact_threshold_N", self.contact_threshold_N, 0.0, None, unit="N"))

    @property
    def num_taxels(self) -> int:
        return self.rows * self.cols

    @property
    def taxel_area_m2(self) -> float:
        return self.pitch_m**2


class TactileArray(LeafSystem):
    """Samples a tactile array every ``period_s`` from the plant's contact results.

    Input ports:

    * ``contact_digest`` (abstract :class:`~hand_drake.sensors.contact_forces.ContactDigest`):
      the plant's contact results read once for every sensor, from a
      :class:`~hand_drake.sensors.contact_forces.ContactDigester` fed by
      ``plant.get_contact_results_output_port()`` (:func:`~hand_drake.sensors.attachment.add_sensor`
      wires one); with sampled output ports it reports the previous plant step, with
      live ones the contact of the state the plant is in.
    * ``body_poses`` (abstract list of RigidTransform X_WB, indexed by BodyIndex):
      ``plant.get_body_poses_output_port()``.

    Output ports (held in discrete state, updated every ``period_s``; zero until the first
    update that sees contact):

    * ``pressure_image`` (rows·cols, Pa): row-major, taxel (i, j) at index i·cols + j;
      row i along K's y, column j along K's x (flat) or around the cylinder.
    * ``normal_force`` (1, N): Σ pressure × taxel area.
    * ``contact_detected`` (1): 1.0 when ``normal_force`` > 0 and ≥ ``contact_threshold_N``,
      else 0.0.
    * ``center_of_pressure`` (3, m): p_KoCp_K, the centre of pressure on the skin in K;
      zeros when nothing is sensed.
    """

    def __init__(self, plant, scene_graph, config: TactileArrayConfig, *,
                 period_s: float = Rates().supervisor_period_s, geometry_ids=(),
                 imperfection: TaxelImperfection = TaxelImperfection(), clock: MachineClock | None = None):
        """``plant`` must be finalized; ``scene_graph`` is its SceneGraph (for geometry
        names). ``geometry_ids`` adds sensed GeometryIds to those the config names.
        ``imperfection``: the taxels' threshold, saturation and noise (default ideal); the
        pressure image, normal force and centre of pressure are computed from the image as
        the taxels read it. ``clock``: when the samples are taken (default ``period_s``
        from t = 0; a free-running sensor's own phase and tick period,
        :mod:`hand_drake.station.clocks`)."""
        super().__init__()
        self.imperfection = imperfection
        if not isinstance(config, TactileArrayConfig):
            raise InputError(f"config must be a TactileArrayConfig, got {type(config).__name__}")
        period = positive_float(f"{config.name} period_s", period_s, "s")
        self.config = config
        self.grid = TaxelGrid(config)
        self.period_s = period
        self.clock = MachineClock(period) if clock is None else clock
        if self.clock.period_s != period or self.clock.offset_s < 0.0:
            raise InputError(f"{config.name} clock must have the nominal period {period!r} s, got {self.clock!r}")
        X_FK = RigidTransform(RollPitchYaw(config.offset_rpy_rad), np.array(config.offset_xyz_m))
        self.attachment = attach(plant, scene_graph, config.frame_name, config.geometry_names,
                                 config.body_names, geometry_ids, sensor_name=config.name, X_FK=X_FK)
        self.set_name(config.name)

        self._sensed_ids = geometry_id_values(self.attachment.geometry_ids)
        self._contact_digest_port = self.DeclareAbstractInputPort(
            "contact_digest", AbstractValue.Make(ContactDigest()))
        self._body_poses_port = self.DeclareAbstractInputPort(
            "body_poses", AbstractValue.Make([RigidTransform()]))

        self._image_state = self.DeclareDiscreteState(config.num_taxels)
        self._force_state = self.DeclareDiscreteState(1)
        self._detected_state = self.DeclareDiscreteState(1)
        self._cop_state = self.DeclareDiscreteState(3)
        self.DeclarePeriodicDiscreteUpdateEvent(self.clock.tick_period_s, self.clock.offset_s, self._update)
        self.DeclareStateOutputPort("pressure_image", self._image_state)
        self.DeclareStateOutputPort("normal_force", self._force_state)
        self.DeclareStateOutputPort("contact_detected", self._detected_state)
        self.DeclareStateOutputPort("center_of_pressure", self._cop_state)

    def X_WK(self, context) -> RigidTransform:
        """Pose of the array frame K in the world, from the ``body_poses`` input."""
        X_WB = self._body_poses_port.Eval(context)[self.attachment.body_index]
        return X_WB @ self.attachment.X_BK

    def compute_image_Pa(self, context) -> np.ndarray:
        """The pressure image (rows, cols), Pa, of the inputs now (what the next update
        will store)."""
        p_WC, f_W = self._contact_digest_port.Eval(context).point_forces(self._sensed_ids)
        if p_WC.shape[0] == 0:
            return np.zeros(self.grid.shape)
        X_KW = self.X_WK(context).inverse()
        R_KW = X_KW.rotation().matrix()
        p_KC = p_WC @ R_KW.T + X_KW.translation()
        f_K = f_W @ R_KW.T
        return self.grid.pressure_image_Pa(p_KC, f_K)

    def _update(self, context, discrete_state):
        image = self.compute_image_Pa(context)
        if self.imperfection.active:
            image = self.imperfection.apply(image, self.config.name, self.clock.sample_index(context.get_time()))
        force = self.grid.normal_force_N(image)
        discrete_state.set_value(self._image_state, image.ravel())
        discrete_state.set_value(self._force_state, [force])
        detected = force > 0.0 and force >= self.config.contact_threshold_N
        discrete_state.set_value(self._detected_state, [1.0 if detected else 0.0])
        discrete_state.set_value(self._cop_state, self.grid.center_of_pressure_K(image))

    def pressure_image(self, context) -> np.ndarray:
        """The held pressure image as a (rows, cols) array, Pa (``context`` is this
        system's own context)."""
        return context.get_discrete_state(self._image_state).value().reshape(self.grid.shape).copy()
