"""The typed scenario: everything a station build and a grasp episode need, loadable from YAML.

A scenario file names only what differs from the defaults below, e.g.::

    object: {name: egg}
    hand: {break_torque_Nm: 0.3}
    rates: {supervisor_period_s: 0.014}

Its ``objects`` section may define objects of its own
(:mod:`hand_drake.station.user_objects`), which extend the catalogue for this scenario:
``object.name`` and ``campaign.objects`` may name them, and :meth:`Scenario.object_spec`
resolves the object through the one catalogue look-up
(:func:`hand_drake.objects.catalogue.get_object_spec` with ``extra``).

Every field has a unit in its name; unknown fields, wrong types and out-of-range values
raise :class:`~hand_drake.errors.InputError` naming the field (``scenario.object.mass_kg``).
Shipped scenarios live in ``hand_drake/scenarios/`` (``defaults.yaml``,
``everything.yaml``); load one by name or by path with :func:`load_scenario`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from functools import cached_property
from pathlib import Path
from typing import Literal, Optional, Union

from hand_drake.errors import InputError, require_finite_in_range
from hand_drake.grasp.program import GraspProgram, Step, figure_20_program
from hand_drake.objects.catalogue import default_object_name, get_object_spec, object_names
from hand_drake.params.rates import Rates
from hand_drake.params.sensors import SensorParams
from hand_drake.params.upenn_hand import MOTORS, grasp_mode_palm_angle
from hand_drake.puma.named_poses import NAMED_POSES
from hand_drake.station.campaign_ranges import CampaignConfig
from hand_drake.station.rates import validate_periods
from hand_drake.station.typed_yaml import from_data, load_yaml_file, to_data
from hand_drake.station.user_objects import UserObjectConfig, resolve_mesh_paths, user_object_spec

SCENARIOS_DIR = Path(__file__).resolve().parent.parent / "scenarios"
_RATES = Rates()
_SENSORS = SensorParams()


@dataclass(frozen=True)
class PlantConfig:
    # 0.875 ms divides the 1.75, 7 and 28 ms controller periods.
    time_step_s: float = _RATES.plant_time_step_s
    # Drake's maintainers' advice for grasping with SAP.
    discrete_contact_approximation: Literal["similar", "sap", "lagged"] = "similar"
    # Choice: sampled output ports (Drake's default): contact results and poses describe
    # the step just taken, which the grasp programs were tuned with. Live ports (False)
    # step the plant by a discrete update and save the simulator's witness-function lookup
    # in every Python system after each step (≈ 6 % of a grasp's wall time), but shift
    # what the sensors see by one step: enough to change where a failed flex pushes an
    # object, and so the outcome of the next attempt (the regrasp system test).
    use_sampled_output_ports: bool = True
    # The soft fingertips' torsional friction (hand_drake.hand.soft_fingertip_torsion),
    # which point contact lacks: it stops a cube held between two fingertips swinging on
    # the line between them. true: in every grasp; false: never; "fingertip_grips" (the
    # default): in the grasps the fingertips alone hold (the tip mode, the spherical
    # mode's precision grip of a small object), where nothing else resists a twist about
    # the line between them. Choice: it costs one Python update per plant step (a third
    # more wall time per grasp), and an enveloping grasp's many link contacts resist the
    # twist without it.
    soft_fingertip_torsion: Union[bool, Literal["fingertip_grips"]] = "fingertip_grips"

    def __post_init__(self):
        require_finite_in_range("plant.time_step_s", self.time_step_s, 1e-5, 0.01, unit="s")


@dataclass(frozen=True)
class RatesConfig:
    """Controller periods (App. C, Fig. 27) and whether the machines run phase-locked.

    ``free_running``: each machine (the PC/AT's servo and primary sensors, the PUMA
    controller, the VAXstation supervisor, the secondary sensors' electronics) ticks on a
    clock of its own, with a phase drawn within its period and a rate error drawn within
    ± ``clock_rate_tolerance_ppm`` (ppm), both from the scenario's seed, and the
    supervisor's commands reach the servo and the PUMA controller through a buffer each
    (:mod:`hand_drake.station.clocks`). Off by default: every clock ticks from t = 0 on its
    nominal period (App. C: "it is convenient to run [them] at a multiple of this")."""

    hand_servo_period_s: float = _RATES.hand_servo_period_s
    puma_controller_period_s: float = _RATES.puma_controller_period_s
    supervisor_period_s: float = _RATES.supervisor_period_s
    free_running: bool = False
    clock_rate_tolerance_ppm: float = _RATES.clock_rate_tolerance_ppm

    def __post_init__(self):
        if not isinstance(self.free_running, bool):
            raise InputError(f"scenario.rates.free_running must be true or false, got {self.free_running!r}")
        require_finite_in_range("scenario.rates.clock_rate_tolerance_ppm", self.clock_rate_tolerance_ppm,
                                0.0, 10000.0, unit="ppm")


@dataclass(frozen=True)
class TableConfig:
    """A table in front of the PUMA; its top is the plane objects rest on (frame T)."""

    top_center_xyz_m: tuple[float, float, float] = (0.60, 0.0, 0.30)
    size_xy_m: tuple[float, float] = (0.50, 0.80)
    thickness_m: float = 0.04
    friction: float = 0.5

    def __post_init__(self):
        for i, s in enumerate(self.size_xy_m):
            require_finite_in_range(f"table.size_xy_m[{i}]", s, 0.05, 5.0, unit="m")
        require_finite_in_range("table.thickness_m", self.thickness_m, 0.005, 1.0, unit="m")
        require_finite_in_range("table.friction", self.friction, 0.0, 5.0)


@dataclass(frozen=True)
class ObjectConfig:
    """The object to grasp (catalogue in :mod:`hand_drake.objects.catalogue`), resting on the table.

    ``name`` ``None`` takes the grasp mode's default object (``hand.mode``; the cylinder
    when no mode is named either, :func:`hand_drake.objects.catalogue.default_object_name`).
    ``xy_m`` is the object's centre in W; ``yaw_deg`` its rotation about W's z.
    ``mass_kg`` / ``friction`` override the catalogue values. ``present: false`` leaves the
    table empty (reach then finds nothing). ``estimate_error_m`` offsets the position the
    supervisor is told (the thesis' "approximate spatial location" from vision).
    """

    name: Optional[str] = None
    present: bool = True
    # Choice: 2 cm beyond the table centre. The side approach's wrist bend θ5 falls 1.35° per
    # cm of x (95.9° at 0.60 m, 93.2° at 0.62 m); reach lines keep 3° from θ5's ±100° limit,
    # so the campaign's ±1 cm offsets stay ≥ 2.5° clear of that margin.
    xy_m: tuple[float, float] = (0.62, 0.0)
    yaw_deg: float = 0.0
    mass_kg: Optional[float] = None
    friction: Optional[float] = None
    force_overweight: bool = False
    estimate_error_m: tuple[float, float, float] = (0.0, 0.0, 0.0)

    def __post_init__(self):
        require_finite_in_range("object.yaw_deg", self.yaw_deg, -360.0, 360.0, unit="deg")
        for i, e in enumerate(self.estimate_error_m):
            require_finite_in_range(f"object.estimate_error_m[{i}]", e, -0.1, 0.1, unit="m")


@dataclass(frozen=True)
class HandConfig:
    """``mode`` (Fig. 7) and breakaway torque; ``None`` takes the object's defaults.

    ``break_torque_calibration_error``: σ (a fraction) of the error between the τ_break a
    reset sets in the clutch and the servo's prediction of it, k · the reset's motor
    torque; drawn per finger and per reset from the scenario's seed. App. B: τ_break "can
    be predicted to within 0.5 %" from the motor current at resetting, so 0.005; 0 makes
    the prediction exact."""

    mode: Optional[str] = None
    break_torque_Nm: Optional[float] = None
    break_torque_calibration_error: float = 0.005

    def __post_init__(self):
        if self.mode is not None:
            grasp_mode_palm_angle(self.mode)
        require_finite_in_range("hand.break_torque_calibration_error", self.break_torque_calibration_error, 0.0, 0.1)


@dataclass(frozen=True)
class ArmConfig:
    """Initial PUMA configuration, by name (see ``hand_drake.puma.named_poses``)."""

    initial_pose: str = "qr"

    def __post_init__(self):
        if self.initial_pose not in NAMED_POSES:
            raise InputError(f"arm.initial_pose must be one of {', '.join(NAMED_POSES)}; got {self.initial_pose!r}")


def check_publish_period_s(name: str, value) -> float:
    """``value`` as the viewer's frame period (s, 1 ms–1 s), or InputError naming ``name``
    (the scenario's field and the CLI flags that override it)."""
    return require_finite_in_range(name, value, 1e-3, 1.0, unit="s")


@dataclass(frozen=True)
class VisualizationConfig:
    meshcat: bool = False
    show_contact_forces: bool = True
    # Draw what the hand senses in Meshcat (hand_drake/station/hand_state_display.py): the
    # taxel pressures on the pads, the inferred clutch states, the running primitive. Only
    # with a Meshcat; publish-only, so it changes no simulation or report.
    show_hand_state: bool = False
    # How often (simulated s) the viewer is sent the bodies', arrays' and contact arrows'
    # poses, and a recording takes a frame: Drake's default, 64 Hz. Each publish is ≈ 32
    # Meshcat messages. A browser drawing in software (no GPU) handled ≈ 600–1750 per
    # second on the 2-core host, so a live view at real time keeps up there with 1/16 s
    # (README, the bench; ``python -m hand_drake.benchmarks.viewer_lag``).
    publish_period_s: float = 1.0 / 64.0

    def __post_init__(self):
        check_publish_period_s("visualization.publish_period_s", self.publish_period_s)


@dataclass(frozen=True)
class LoggingConfig:
    """Every controller's commanded and measured signals, logged with ``VectorLogSink``."""

    enabled: bool = True
    # Logs are sampled at this period (the PUMA controller's, by default).
    period_s: float = _RATES.puma_controller_period_s

    def __post_init__(self):
        require_finite_in_range("logging.period_s", self.period_s, 1e-4, 1.0, unit="s")


@dataclass(frozen=True)
class FaultsConfig:
    """Faults a trial can inject (:mod:`hand_drake.station.faults`); all off by
    default.

    ``tactile_dead``: the palm's tactile array reads nothing. ``encoder_noise_counts``:
    standard deviation (counts, 4000 per revolution) of whole-count noise on every hand
    motor encoder reading. ``motor_torque_fraction``: the ``weak_motors`` (thumb,
    finger_a, finger_b, palm) give only this fraction of the commanded torque.
    ``knock_object_at_s``: at this simulated time the object is hit by the impulse
    ``knock_impulse_Ns`` (N·s, in W, at its centre of mass) spread over
    ``knock_duration_s`` (rounded to whole plant steps).
    """

    tactile_dead: bool = False
    encoder_noise_counts: float = 0.0
    motor_torque_fraction: float = 1.0
    weak_motors: tuple[str, ...] = ("thumb", "finger_a", "finger_b", "palm")
    knock_object_at_s: Optional[float] = None
    # Choice: across the default side approach (along W x), 1 N·s sends the 0.21 kg
    # cylinder sideways at about 5 m/s, out of the closing fingers.
    knock_impulse_Ns: tuple[float, float, float] = (0.0, 1.0, 0.0)
    knock_duration_s: float = 0.007

    def __post_init__(self):
        require_finite_in_range("faults.encoder_noise_counts", self.encoder_noise_counts, 0.0, 1000.0, unit="counts")
        require_finite_in_range("faults.motor_torque_fraction", self.motor_torque_fraction, 0.0, 1.0)
        if not self.weak_motors:
            raise InputError(f"faults.weak_motors must name at least one of {', '.join(MOTORS)}")
        for name in self.weak_motors:
            if name not in MOTORS:
                raise InputError(f"faults.weak_motors: {name!r} is not one of {', '.join(MOTORS)}")
        if self.knock_object_at_s is not None:
            require_finite_in_range("faults.knock_object_at_s", self.knock_object_at_s, 0.0, 3600.0, unit="s")
        for i, j in enumerate(self.knock_impulse_Ns):
            require_finite_in_range(f"faults.knock_impulse_Ns[{i}]", j, -10.0, 10.0, unit="N·s")
        require_finite_in_range("faults.knock_duration_s", self.knock_duration_s, 1e-4, 1.0, unit="s")


@dataclass(frozen=True)
class SensorsConfig:
    """The hand's sensors' imperfections (App. C), on by default; every default and its
    source is in :mod:`hand_drake.params.sensors`. ``ideal: true`` zeroes them all (the
    encoders stay quantised at ``encoder_counts_per_rev``). Noise is seeded from the
    scenario's seed: the same seed gives the same readings.

    Potentiometers: rounded to ``potentiometer_resolution_rad``, plus white noise of
    ``potentiometer_noise_std_rad`` (σ). Tendon tension: an offset drawn once per finger
    (σ ``tendon_offset_std_Nm``), white noise (σ ``tendon_noise_std_Nm``), rounded to
    ``tendon_resolution_Nm``. Tactile taxels: a reading of ``taxel_noise_fraction`` (σ,
    relative) noise, clipped at ``taxel_saturation_Pa``, and 0 below
    ``taxel_threshold_Pa``. Fingertip force/moment: white noise per axis (σ
    ``force_torque_force_noise_std_N``, ``force_torque_moment_noise_std_Nm``)."""

    ideal: bool = False
    encoder_counts_per_rev: int = _SENSORS.encoder_counts_per_rev
    potentiometer_resolution_rad: float = _SENSORS.potentiometer_resolution_rad
    potentiometer_noise_std_rad: float = _SENSORS.potentiometer_noise_std_rad
    tendon_resolution_Nm: float = _SENSORS.tendon_resolution_Nm
    tendon_noise_std_Nm: float = _SENSORS.tendon_noise_std_Nm
    tendon_offset_std_Nm: float = _SENSORS.tendon_offset_std_Nm
    taxel_threshold_Pa: float = _SENSORS.taxel_threshold_Pa
    taxel_saturation_Pa: float = _SENSORS.taxel_saturation_Pa
    taxel_noise_fraction: float = _SENSORS.taxel_noise_fraction
    force_torque_force_noise_std_N: float = _SENSORS.force_torque_force_noise_std_N
    force_torque_moment_noise_std_Nm: float = _SENSORS.force_torque_moment_noise_std_Nm

    def __post_init__(self):
        if not isinstance(self.ideal, bool):
            raise InputError(f"scenario.sensors.ideal must be true or false, got {self.ideal!r}")
        if self.encoder_counts_per_rev != _SENSORS.encoder_counts_per_rev:
            # The drives' and the servo's gains are the params' 4000-count encoder's.
            raise InputError(f"scenario.sensors.encoder_counts_per_rev must be {_SENSORS.encoder_counts_per_rev} "
                             f"(App. C's encoders), got {self.encoder_counts_per_rev!r}")
        for name, unit, high in (("potentiometer_resolution_rad", "rad", 0.1), ("potentiometer_noise_std_rad", "rad", 0.1),
                                 ("tendon_resolution_Nm", "N·m", 1.0), ("tendon_noise_std_Nm", "N·m", 1.0),
                                 ("tendon_offset_std_Nm", "N·m", 1.0), ("taxel_threshold_Pa", "Pa", 1e6),
                                 ("taxel_saturation_Pa", "Pa", 1e9), ("taxel_noise_fraction", "", 1.0),
                                 ("force_torque_force_noise_std_N", "N", 10.0),
                                 ("force_torque_moment_noise_std_Nm", "N·m", 1.0)):
            require_finite_in_range(f"scenario.sensors.{name}", getattr(self, name), 0.0, high, unit=unit)
        if self.taxel_saturation_Pa <= self.taxel_threshold_Pa:
            raise InputError(f"scenario.sensors.taxel_saturation_Pa ({self.taxel_saturation_Pa:g} Pa) must exceed "
                             f"taxel_threshold_Pa ({self.taxel_threshold_Pa:g} Pa)")

    def effective(self) -> SensorParams:
        """The imperfections the station builds with: these settings, or (``ideal``) none:
        zero noise, offsets and resolutions, no taxel threshold, no saturation."""
        values = {name: getattr(self, name) for name in SensorParams.__dataclass_fields__}
        if self.ideal:
            values.update({name: 0.0 for name in values if name != "encoder_counts_per_rev"})
            values["taxel_saturation_Pa"] = math.inf
        return SensorParams(**values)


@dataclass(frozen=True)
class StepConfig:
    """One program step as written in YAML (see :mod:`hand_drake.grasp.program`)."""

    primitive: str
    params: dict = field(default_factory=dict)
    label: Optional[str] = None
    on_failure: str = "abort"


@dataclass(frozen=True)
class ProgramConfig:
    """A grasp program; ``steps: null`` is the default Fig. 20 program."""

    steps: Optional[tuple[StepConfig, ...]] = None
    max_attempts: int = 8
    approach_angle_step_deg: float = 5.0
    approach_angle_deg: float = 0.0
    lift_height_m: float = 0.12
    hold_s: float = 1.0

    def __post_init__(self):
        require_finite_in_range("program.approach_angle_deg", self.approach_angle_deg, -180.0, 180.0, unit="deg")
        require_finite_in_range("program.lift_height_m", self.lift_height_m, 0.0, 0.5, unit="m")
        require_finite_in_range("program.hold_s", self.hold_s, 0.0, 60.0, unit="s")
        self.grasp_program()  # validates the steps, attempts and angle step now, not at build

    def grasp_program(self):
        """The :class:`~hand_drake.grasp.program.GraspProgram` these settings describe."""
        if self.steps is None:
            return figure_20_program(lift_height_m=self.lift_height_m, hold_s=self.hold_s,
                                     max_attempts=self.max_attempts, approach_angle_step_deg=self.approach_angle_step_deg)
        steps = tuple(Step(s.primitive, dict(s.params), s.label, s.on_failure) for s in self.steps)
        return GraspProgram(steps, max_attempts=self.max_attempts, approach_angle_step_deg=self.approach_angle_step_deg)


@dataclass(frozen=True)
class Scenario:
    name: str = "defaults"
    seed: int = 0
    # The episode ends (as a failure) if the program has not finished by then.
    max_sim_time_s: float = 60.0
    plant: PlantConfig = field(default_factory=PlantConfig)
    rates: RatesConfig = field(default_factory=RatesConfig)
    table: TableConfig = field(default_factory=TableConfig)
    object: ObjectConfig = field(default_factory=ObjectConfig)
    hand: HandConfig = field(default_factory=HandConfig)
    arm: ArmConfig = field(default_factory=ArmConfig)
    program: ProgramConfig = field(default_factory=ProgramConfig)
    visualization: VisualizationConfig = field(default_factory=VisualizationConfig)
    logging: LoggingConfig = field(default_factory=LoggingConfig)
    faults: FaultsConfig = field(default_factory=FaultsConfig)
    sensors: SensorsConfig = field(default_factory=SensorsConfig)
    campaign: CampaignConfig = field(default_factory=CampaignConfig)
    # The scenario's own objects, by name (:mod:`hand_drake.station.user_objects`).
    objects: dict[str, UserObjectConfig] = field(default_factory=dict)

    def __post_init__(self):
        if isinstance(self.seed, bool) or not isinstance(self.seed, int) or not 0 <= self.seed < 2**63:
            raise InputError(f"seed must be an integer in [0, 2^63), got {self.seed!r}")
        require_finite_in_range("max_sim_time_s", self.max_sim_time_s, 0.01, 3600.0, unit="s")
        validate_periods(
            plant_time_step_s=self.plant.time_step_s,
            hand_servo_period_s=self.rates.hand_servo_period_s,
            puma_controller_period_s=self.rates.puma_controller_period_s,
            supervisor_period_s=self.rates.supervisor_period_s)
        names = object_names(self.user_objects)
        if self.object.name is not None:
            get_object_spec(self.object.name, extra=self.user_objects)
        for name in self.campaign.objects:
            if name not in names:
                raise InputError(f"campaign.objects: {name!r} is not one of {', '.join(names)}")
        if self.object.present:
            self._check_footprint()

    @cached_property
    def user_objects(self) -> dict:
        """The scenario's own objects as ObjectSpecs, by name (mesh files read once)."""
        return {name: user_object_spec(name, config, where=f"scenario.objects.{name}") for name, config in self.objects.items()}

    def object_spec(self):
        """The object to grasp (``object.name``, or the mode's default object) with the
        scenario's mass and friction overrides: the one look-up the station builder and
        the CLI use. InputError as :func:`~hand_drake.objects.catalogue.get_object_spec`."""
        o = self.object
        return get_object_spec(o.name or default_object_name(self.hand.mode), mass_kg=o.mass_kg, friction=o.friction,
                               force_overweight=o.force_overweight, extra=self.user_objects)

    def _check_footprint(self):
        """InputError unless the object's bounding circle (about its centre, ``object.xy_m``)
        lies on the table top."""
        o, t = self.object, self.table
        name = o.name or default_object_name(self.hand.mode)
        radius = get_object_spec(name, extra=self.user_objects).bounding_radius_m
        half = (t.size_xy_m[0] / 2.0, t.size_xy_m[1] / 2.0)
        centre = t.top_center_xyz_m[:2]
        if any(abs(o.xy_m[i] - centre[i]) + radius > half[i] + 1e-12 for i in range(2)):
            raise InputError(
                f"scenario.object.xy_m: {name}'s footprint (radius {radius * 100:.1f} cm about ({o.xy_m[0]:g}, {o.xy_m[1]:g}) m) "
                f"is not on the table top (x {centre[0] - half[0]:g}–{centre[0] + half[0]:g} m, "
                f"y {centre[1] - half[1]:g}–{centre[1] + half[1]:g} m)")


def scenario_from_data(data: dict) -> Scenario:
    return from_data(Scenario, data, "scenario")


def scenario_file(name_or_path) -> Path:
    """The YAML file of a shipped scenario's name, or the path itself if it is a file."""
    text = str(name_or_path)
    path = Path(text)
    if not path.suffix and (SCENARIOS_DIR / f"{text}.yaml").is_file():
        return SCENARIOS_DIR / f"{text}.yaml"
    if not path.is_file():
        shipped = ", ".join(sorted(p.stem for p in SCENARIOS_DIR.glob("*.yaml")))
        raise InputError(f"scenario {text!r} is neither a file nor a shipped scenario ({shipped})")
    return path


def load_scenario(name_or_path="defaults") -> Scenario:
    """A shipped scenario by name (``defaults``, ``everything``, ``user_objects``) or a YAML
    file by path. Mesh paths of its own objects are taken relative to the file."""
    path = scenario_file(name_or_path)
    data = resolve_mesh_paths(load_yaml_file(path), path.resolve().parent)
    data.setdefault("name", path.stem)
    return scenario_from_data(data)


def scenario_to_yaml(scenario: Scenario) -> str:
    import yaml

    return yaml.safe_dump(to_data(scenario), sort_keys=False)


def with_overrides(scenario: Scenario, **sections) -> Scenario:
    """``with_overrides(s, object={"name": "egg"}, hand={"mode": "spherical"})``: a copy of
    ``scenario`` with some fields of some sections replaced (validated)."""
    changes = {}
    for section, values in sections.items():
        current = getattr(scenario, section)
        if isinstance(values, dict):
            merged = dict(to_data(current))
            merged.update(values)
            changes[section] = from_data(type(current), merged, f"scenario.{section}")
        else:
            changes[section] = values
    return replace(scenario, **changes)
