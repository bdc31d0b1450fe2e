"""Trial sampling: reproducible per trial, inside the campaign's ranges."""

import pytest

from hand_drake.station.campaign_ranges import CampaignConfig
from hand_drake.campaign.sampling import sample_trial, sample_trials
from hand_drake.campaign.trial import scenario_for_trial
from hand_drake.errors import InputError
from hand_drake.station.scenario import scenario_from_data

WIDE = CampaignConfig(objects=("cylinder", "box", "egg"), modes=("cylindrical", "spherical"),
                      x_offset_m=(-0.02, 0.01), y_offset_m=(0.0, 0.03), yaw_deg=(-30.0, 45.0),
                      mass_kg=(0.05, 0.4), friction=(0.2, 1.0), break_torque_Nm=(0.3, 1.1))


def test_same_seed_same_trials_and_trial_i_does_not_depend_on_the_campaign_size():
    assert sample_trials(WIDE, 7, 20) == sample_trials(WIDE, 7, 20)
    assert sample_trials(WIDE, 7, 50)[:20] == sample_trials(WIDE, 7, 20)
    assert sample_trial(WIDE, 7, 13) == sample_trials(WIDE, 7, 20)[13]


def test_different_seeds_differ():
    a, b = sample_trials(WIDE, 1, 10), sample_trials(WIDE, 2, 10)
    assert all(x.x_offset_m != y.x_offset_m for x, y in zip(a, b))
    assert len({t.seed for t in a}) == 10


def test_samples_lie_in_their_ranges_and_cover_the_names():
    trials = sample_trials(WIDE, 3, 300)
    for t in trials:
        assert -0.02 <= t.x_offset_m <= 0.01 and 0.0 <= t.y_offset_m <= 0.03
        assert -30.0 <= t.yaw_deg <= 45.0 and 0.05 <= t.mass_kg <= 0.4
        assert 0.2 <= t.friction <= 1.0 and 0.3 <= t.break_torque_Nm <= 1.1
    assert {t.object for t in trials} == {"cylinder", "box", "egg"}
    assert {t.mode for t in trials} == {"cylindrical", "spherical"}


def test_null_ranges_keep_the_scenario_values():
    config = CampaignConfig(objects=("box",), modes=None, x_offset_m=None, y_offset_m=None, yaw_deg=None)
    t = sample_trial(config, 0, 0)
    assert (t.mode, t.x_offset_m, t.y_offset_m, t.yaw_deg, t.mass_kg, t.friction, t.break_torque_Nm) == \
        (None, 0.0, 0.0, 0.0, None, None, None)
    scenario = scenario_for_trial({"hand": {"mode": "spherical"}, "object": {"xy_m": [0.55, 0.05]}}, t)
    assert scenario.hand.mode == "spherical"  # the scenario's mode is kept, not reset to the default
    assert scenario.object.xy_m == (0.55, 0.05) and scenario.object.name == "box"


def test_a_trial_scenario_applies_every_sampled_value():
    t = sample_trial(WIDE, 5, 2)
    s = scenario_for_trial({"object": {"xy_m": [0.6, 0.0], "yaw_deg": 5.0}}, t)
    assert s.seed == t.seed and s.object.name == t.object and s.hand.mode == t.mode
    assert s.object.xy_m == pytest.approx((0.6 + t.x_offset_m, t.y_offset_m))
    assert s.object.yaw_deg == pytest.approx(5.0 + t.yaw_deg)
    assert (s.object.mass_kg, s.object.friction, s.hand.break_torque_Nm) == (t.mass_kg, t.friction, t.break_torque_Nm)


@pytest.mark.parametrize("data, message", [
    ({"objects": []}, r"campaign\.objects must name at least one object"),
    ({"modes": []}, r"campaign\.modes must be null or name at least one mode"),
    ({"modes": ["grip"]}, r"campaign\.modes: 'grip' is not one of"),
    ({"mass_kg": [0.0, 0.1]}, r"campaign\.mass_kg\[0\] must be in \[0.001, 50\] kg"),
    ({"friction": [0.5, 0.4]}, r"campaign\.friction must be \[low, high\] with low <= high"),
    ({"trial_timeout_s": 0.5}, r"campaign\.trial_timeout_s must be in \[1, 86400\] s"),
    ({"x_offset_m": [0.0]}, r"campaign\.x_offset_m must have 2 entries"),
])
def test_bad_campaign_sections_name_the_field(data, message):
    with pytest.raises(InputError, match=message):
        scenario_from_data({"campaign": data})
