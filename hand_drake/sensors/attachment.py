"""Binding a sensor's configuration to a plant: the frame it is attached to and the
collision geometries whose contacts it senses.

Names may be plain (``hand_palm_tactile``) when they are unique in the plant, or scoped
by model instance (``hand::hand_palm_tactile``) when they are not. Geometry names are
matched against SceneGraph's names, which MultibodyPlant scopes by model instance
(``hand::hand_palm_pad``); a plain geometry name matches the part after the last ``::``.
Every lookup failure is an :class:`~hand_drake.errors.InputError` naming the field.
"""

from __future__ import annotations

import difflib
from dataclasses import dataclass

from pydrake.geometry import GeometryId, Role
from pydrake.math import RigidTransform
from pydrake.multibody.tree import ModelInstanceIndex

from hand_drake.errors import InputError
from hand_drake.sensors.contact_forces import add_contact_digester

_SCOPE = "::"


@dataclass(frozen=True)
class Attachment:
    """Where a sensor sits in a plant and what it senses.

    ``body_index`` is the body B that carries the sensor frame K (or S); ``X_BK`` is K's
    fixed pose in B; ``geometry_ids`` the sensed proximity geometries.
    """

    body_index: int
    X_BK: RigidTransform
    geometry_ids: frozenset


def _split_scope(name: str):
    if _SCOPE in name:
        scope, _, local = name.rpartition(_SCOPE)
        return scope, local
    return None, name


def _hint(name: str, candidates) -> str:
    close = difflib.get_close_matches(name, sorted(set(candidates)), n=3)
    return f"; did you mean {', '.join(repr(c) for c in close)}?" if close else ""


def _model_instances(plant, scope, field):
    if scope is None:
        return [ModelInstanceIndex(i) for i in range(plant.num_model_instances())]
    if not plant.HasModelInstanceNamed(scope):
        names = [plant.GetModelInstanceName(ModelInstanceIndex(i)) for i in range(plant.num_model_instances())]
        raise InputError(f"{field}: no model instance {scope!r} in the plant{_hint(scope, names)}")
    return [plant.GetModelInstanceByName(scope)]


def _require_finalized(plant):
    if not plant.is_finalized():
        raise InputError("plant must be finalized (plant.Finalize()) before sensors are attached to it")


def resolve_frame(plant, frame_name: str, *, field: str = "frame_name"):
    """The plant's frame named ``frame_name`` (plain if unique, or ``model::frame``)."""
    _require_finalized(plant)
    scope, local = _split_scope(frame_name)
    matches, all_names = [], []
    for instance in _model_instances(plant, scope, field):
        for index in plant.GetFrameIndices(instance):
            frame = plant.get_frame(index)
            all_names.append(frame.name())
            if frame.name() == local:
                matches.append(frame)
    if not matches:
        raise InputError(f"{field}: unknown frame {frame_name!r}{_hint(local, all_names)}")
    if len(matches) > 1:
        raise InputError(
            f"{field}: frame name {frame_name!r} is in several model instances; "
            "scope it as 'model_instance::frame'")
    return matches[0]


def _resolve_body(plant, body_name: str, field: str):
    scope, local = _split_scope(body_name)
    matches, all_names = [], []
    for instance in _model_instances(plant, scope, field):
        for index in plant.GetBodyIndices(instance):
            body = plant.get_body(index)
            all_names.append(body.name())
            if body.name() == local:
                matches.append(body)
    if not matches:
        raise InputError(f"{field}: unknown body {body_name!r}{_hint(local, all_names)}")
    if len(matches) > 1:
        raise InputError(
            f"{field}: body name {body_name!r} is in several model instances; scope it as 'model_instance::body'")
    return matches[0]


def resolve_geometries(plant, scene_graph, geometry_names=(), body_names=(), geometry_ids=(),
                       *, sensor_name: str = "sensor") -> frozenset:
    """The GeometryIds of the proximity geometries named, of every proximity geometry of
    the bodies named, and of the ids given. Raises InputError if a name is unknown or
    ambiguous, an id is not a proximity geometry, or nothing at all is sensed."""
    _require_finalized(plant)
    inspector = scene_graph.model_inspector()
    proximity_ids = inspector.GetAllGeometryIds(Role.kProximity)
    sensed = set()
    for name in geometry_names:
        scoped = _SCOPE in name
        matches = [
            gid for gid in proximity_ids
            if inspector.GetName(gid) == name or (not scoped and _split_scope(inspector.GetName(gid))[1] == name)]
        if not matches:
            local_names = [_split_scope(inspector.GetName(gid))[1] for gid in proximity_ids]
            raise InputError(
                f"{sensor_name}.geometry_names: no collision geometry named {name!r}{_hint(name, local_names)}")
        if len(matches) > 1:
            raise InputError(
                f"{sensor_name}.geometry_names: {name!r} names {len(matches)} collision geometries; "
                "scope it as 'model_instance::geometry'")
        sensed.add(matches[0])
    for name in body_names:
        body = _resolve_body(plant, name, f"{sensor_name}.body_names")
        ids = plant.GetCollisionGeometriesForBody(body)
        if not ids:
            raise InputError(f"{sensor_name}.body_names: body {name!r} has no collision geometry")
        sensed.update(ids)
    proximity_set = set(proximity_ids)
    for gid in geometry_ids:
        if not isinstance(gid, GeometryId) or gid not in proximity_set:
            raise InputError(f"{sensor_name}.geometry_ids: {gid!r} is not a proximity geometry of this scene graph")
        sensed.add(gid)
    if not sensed:
        raise InputError(f"{sensor_name}: senses no geometry; give geometry_names, body_names or geometry_ids")
    return frozenset(sensed)


def attach(plant, scene_graph, frame_name, geometry_names=(), body_names=(), geometry_ids=(),
           *, sensor_name: str = "sensor", X_FK: RigidTransform | None = None) -> Attachment:
    """Resolves a sensor's frame and sensed geometries (see :func:`resolve_frame`,
    :func:`resolve_geometries`). The sensor frame K is the named frame F moved by
    ``X_FK`` (identity if None)."""
    frame = resolve_frame(plant, frame_name, field=f"{sensor_name}.frame_name")
    ids = resolve_geometries(plant, scene_graph, geometry_names, body_names, geometry_ids, sensor_name=sensor_name)
    X_BK = frame.GetFixedPoseInBodyFrame()
    if X_FK is not None:
        X_BK = X_BK @ X_FK
    return Attachment(int(frame.body().index()), X_BK, ids)


def add_sensor(builder, plant, sensor, contact_digest=None):
    """Adds ``sensor`` (a TactileArray or FingertipForceTorque) to ``builder`` and connects
    its ``body_poses`` input to ``plant`` and its ``contact_digest`` input to the output
    port ``contact_digest`` (a :class:`~hand_drake.sensors.contact_forces.ContactDigester`'s,
    so that sensors can share one; None: a digester of the sensor's own, fed by the
    plant's contact results). Returns the sensor."""
    builder.AddSystem(sensor)
    if contact_digest is None:
        contact_digest = add_contact_digester(builder, plant)
    builder.Connect(contact_digest, sensor.GetInputPort("contact_digest"))
    builder.Connect(plant.get_body_poses_output_port(), sensor.GetInputPort("body_poses"))
    return sensor
