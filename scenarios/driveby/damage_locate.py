"""Locating a stiffness loss from the apparent profile: the contact-point response's change
between a sound and a damaged survey of one road.

The contact-point response (``contact``) is the road plus the bridge's deflection under each
tyre: the *apparent profile* a vehicle sees (OBrien, E.J. & Keenahan, J., 2015, "Drive-by damage
detection in bridges using the apparent profile", Struct. Control Health Monit. 22(5),
813-825). Two surveys of one road at the same speeds, before and after the damage: the road
cancels in their difference, the bridge's deflection under the vehicle does not. Below the
bridge's first frequency (``LOWPASS_SHARE`` of it) the bridge follows a slow vehicle
quasi-statically, and the difference under tyre j is the change of the static deflection

    dw_j(t) = - sum_i P_i dF(x_j(t), x_i(t))    [m, upward],

P_i the tyres' static loads [N], dF(x, x') the change of the deck's vertical flexibility [m/N]
(deflection at x under a unit load at x'). For a simply supported beam that lost a share
``loss`` of EI over a zone Z, by virtual work (the beam is statically determinate, so its
moments do not change),

    dF(x, x') = loss / (1 - loss) / EI * integral over Z of m(s; x) m(s; x') ds,

m(s; x) the moment at s under a unit load at x (``closed_form_flexibility_change``, the tests'
oracle of the finite-element ``flexibility``). ``locate_profile`` fits that shape, computed for
every candidate zone of the given length on the bridge's finite-element model
(``bridges.damaged_beam`` with ``REFERENCE_LOSS``, exact also for a continuous beam), to the
measured difference twice differentiated in time (the accelerations the sensors measure, where
their noise is white), every tyre and every pass pair at once, by least squares: the zone is the
best-fitting candidate, the loss follows from the fitted amplitude. The vehicle knows which way
it drove, so x and L - x are told apart.

How well: the sensor noise (another survey, independent of the first) is what is left in the
difference. Its effect on the answer is found by a parametric bootstrap (Efron & Tibshirani
1993, "An Introduction to the Bootstrap", ch. 6): the fitted zone's template plus ``BOOTSTRAP``
fresh draws of the accelerometers' known noise (two surveys' worth), each located again; the
95 % interval of those centres and the standard deviation of their losses. The template's
amplitude there is not the fitted one: the search over the candidates picks the one the noise
helps most, so the fitted amplitude is inflated where the noise is comparable with the change,
and a bootstrap about it is too sure (on the 30+30 m girder with a car, unflagged locations
that fresh surveys did not reproduce). The bootstrap's amplitude is the one whose square sum is
what the best candidate explains less the median of what it explains of noise alone (the
search's own gain; the bootstrap's draws without a loss): fewer true locations pass at low
signal-to-noise, and fewer wrong ones (docs/driveby.md). A location is
flagged ``"location uncertain"`` where the interval reaches beyond ``POSITION_TOLERANCE`` of the
span (the issue's L / 8) from the centre found, and the loss is flagged ``"no loss found"``
where the best candidate explains no more of the difference than the best one explains of noise
alone in ``NULL_LEVEL`` % of the bootstrap's draws (the search over the candidates lets noise fit
one of them: a test against the noise's own best fit, not the one zone's amplitude).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from bridge_ffrf import validation as v

from .contact import contact_accelerations, road_accelerations
from .damage_zones import REFERENCE_LOSS, ZoneChanges, deflection_under_tyres, zone_changes
from .sensors import SensorNoise

#: The low-pass of the difference, a share of the bridge's first frequency [-] (ours: below the
#: first mode, where the bridge follows the vehicle quasi-statically; on the 25 m beam at 5 m/s
#: 1 and 2 Hz located a 30 % loss alike, 3 Hz, above the 2.5 Hz mode, worse: docs/driveby.md).
LOWPASS_SHARE = 0.6
#: Noise draws of the bootstrap [-].
BOOTSTRAP = 40
#: The percentile [%] of the best fit's share on noise alone (the bootstrap's draws, no loss) that a
#: loss must exceed to be found: the search over every candidate zone lets noise alone fit one of them.
NULL_LEVEL = 95.0
#: The first seed of the noise draws (far from the study's survey seeds, ``study.noise_seed``).
BANK_SEED = 3_000_000_000
#: Samples kept per period of the low-pass [-] (the fit uses every so many samples of the
#: low-passed signals: 10 per period, far above the 2 the band needs).
KEEP_PER_CYCLE = 10
#: The position's tolerance, a share of the span [-] (the issue's damage target: within L / 8).
POSITION_TOLERANCE = 1 / 8


def profile_difference(sound, damaged, f_low: float) -> np.ndarray:
    """(n, n_tyres) [m/s^2]: the damaged survey's contact-point accelerations minus the sound
    survey's, low-passed at ``f_low`` [Hz]; the two records must be of the same vehicle at the
    same speed along the same path."""
    v.positive("profile_difference", "f_low", f_low, "Hz")
    same = sound.tyre_x.shape == damaged.tyre_x.shape and np.allclose(sound.tyre_x, damaged.tyre_x, atol=1e-6)
    if not same:
        raise ValueError(
            f"profile_difference: the two records must be at the same speed along the same path "
            f"(speeds {sound.speed:g} and {damaged.speed:g} m/s, {len(sound.time)} and {len(damaged.time)} samples)"
        )
    return contact_accelerations(sound.model, damaged.accelerations - sound.accelerations, sound.fs, f_low)


@dataclass(frozen=True, eq=False)
class ProfileLocation:
    """What ``Locator.locate`` found: ``centre`` [m] (x, the model's) of a zone of ``length``
    [m], ``interval`` [m] its bootstrap's 95 % range, ``amplitude`` [-] the fitted template's
    over the ``REFERENCE_LOSS`` one's, ``loss`` [-] and its standard uncertainty ``u_loss`` [-],
    ``flag`` (``"ok"``, ``"no loss found"``, ``"location uncertain"`` or both)."""

    centre: float
    length: float
    interval: tuple[float, float]
    amplitude: float
    loss: float
    u_loss: float
    flag: str


def _loss(amplitude: float) -> float:
    """The loss [-] whose loss / (1 - loss) is ``amplitude`` times the reference's (module docstring)."""
    q = amplitude * REFERENCE_LOSS / (1 - REFERENCE_LOSS)
    return q / (1 + q)


@dataclass(frozen=True, eq=False)
class Locator:
    """The candidate zones of one bridge and survey (``make_locator``): ``centres`` [m], zone
    ``length`` [m], ``span`` [m], low-pass ``f_low`` [Hz], the samples kept ``stride`` [-],
    ``templates`` (n_centres, samples) [m/s^2] and ``noise`` (draws, samples) [m/s^2], the sensor
    noise of two surveys through ``profile_difference`` (the bootstrap's first ``BOOTSTRAP``
    draws, then those of ``monte_carlo``)."""

    centres: np.ndarray
    length: float
    span: float
    f_low: float
    stride: int
    templates: np.ndarray
    noise: np.ndarray

    def difference(self, pairs) -> np.ndarray:
        """The pairs' ``profile_difference`` on the bridge, every tyre, end to end [m/s^2]."""
        return np.concatenate([self._keep(s, profile_difference(s, d, self.f_low)) for s, d in pairs])

    def _keep(self, record, signal) -> np.ndarray:
        return signal[record.on_bridge][:: self.stride].ravel()

    def _fit(self, data: np.ndarray):
        """(best candidates' indices, their amplitudes [-], the share of the data's square sum
        they explain [-]) of the least squares data ~ a T_c, a >= 0 (a loss, not a gain), for
        ``data`` (samples,) or (draws, samples)."""
        data = np.atleast_2d(data)
        dot = data @ self.templates.T
        norm = np.einsum("ij,ij->i", self.templates, self.templates)
        explained = np.clip(dot, 0.0, None) ** 2 / norm
        k = np.argmax(explained, axis=1)
        rows = np.arange(len(k))
        return k, np.clip(dot[rows, k] / norm[k], 0.0, None), explained[rows, k]

    def locate(self, data: np.ndarray) -> ProfileLocation:
        """The zone that best explains ``data`` (``difference``), with its bootstrap (module docstring)."""
        (k,), (amplitude,), (explained,) = self._fit(data)
        t = self.templates[k]
        boot = self.noise[:BOOTSTRAP]
        null = self._fit(boot)[2]  # the share noise alone explains at its best-fitting candidate
        centred = np.sqrt(max(explained - np.median(null), 0.0) / (t @ t))  # less the search's own gain
        found = self.centres[self._fit(centred * t[None, :] + boot)[0]]
        u_amplitude = float(np.std(boot @ t / (t @ t), ddof=1))  # the amplitude's error at the zone found
        lo, hi = np.percentile(found, [2.5, 97.5])
        loss = _loss(amplitude)
        u = u_amplitude * abs(_loss(amplitude + 1e-6) - _loss(amplitude - 1e-6)) / 2e-6  # GUM 5.1.2, linearised
        flags = [] if explained > np.percentile(null, NULL_LEVEL) else ["no loss found"]
        if max(hi - self.centres[k], self.centres[k] - lo) > POSITION_TOLERANCE * self.span:
            flags.append("location uncertain")
        return ProfileLocation(float(self.centres[k]), self.length, (float(lo), float(hi)), float(amplitude), loss, u,
                               "; ".join(flags) or "ok")  # fmt: skip

    def monte_carlo(self, clean: np.ndarray, true_centre: float) -> dict:
        """Fresh noise draws (after the bootstrap's) added to the noise-free ``clean`` difference,
        each located: the share located (unflagged and within ``POSITION_TOLERANCE`` of the span
        of ``true_centre`` [m]), the share unflagged but farther (silent: wrong, not flagged), the
        95th percentile of the centre's error [m] and the losses' mean and standard deviation [-]."""
        found = [self.locate(clean + n) for n in self.noise[BOOTSTRAP:]]
        error = np.abs([f.centre - true_centre for f in found])
        ok = np.array([f.flag == "ok" for f in found])
        near = error <= POSITION_TOLERANCE * self.span
        losses = [f.loss for f in found]
        return {"located_share": float(np.mean(ok & near)), "silent_share": float(np.mean(ok & ~near)),
                "x_error_p95": float(np.percentile(error, 95)), "loss_mean": float(np.mean(losses)),
                "loss_sd": float(np.std(losses, ddof=1))}  # fmt: skip


def make_locator(model, records, length: float, f1: float, noise_psd: float, draws: int = BOOTSTRAP, seed=BANK_SEED,
                 changes: ZoneChanges | None = None, lane_y: float = 0.0):  # fmt: skip
    """The ``Locator`` of a bridge ``model`` for surveys of ``records``' speeds and paths (the
    sound survey's; one record per speed): zones of ``length`` [m] (``changes``, by default a
    beam's ``zone_changes``; the tyres' lines about ``lane_y`` [m]), the low-pass
    ``LOWPASS_SHARE`` of the first frequency ``f1`` [Hz], ``draws`` (at least ``BOOTSTRAP``)
    draws of two surveys' noise of the one-sided PSD ``noise_psd`` [(m/s^2)^2/Hz] from the seeds
    ``seed``, ``seed + 1``, ..."""
    f_low = LOWPASS_SHARE * v.positive("make_locator", "f1", f1, "Hz")
    v.integer("make_locator", "draws", draws, low=BOOTSTRAP)
    if not records:
        raise ValueError("make_locator: records must hold at least one record")
    changes = zone_changes(model, length) if changes is None else changes
    if not np.isclose(changes.length, length):
        raise ValueError(f"make_locator: changes are of zones of {changes.length:g} m, not {length:g} m")
    x = changes.x
    span = float(x[-1] - x[0])
    stride = max(1, int(records[0].fs / (KEEP_PER_CYCLE * f_low)))
    probe = Locator(changes.centres, float(length), span, f_low, stride, np.zeros((0, 0)), np.zeros((0, 0)))
    templates = []
    for dF in changes.changes:
        parts = [probe._keep(r, road_accelerations(deflection_under_tyres(r, x, dF, changes.tyre_lines(r, lane_y)),
                                                   r.fs, f_low)) for r in records]  # fmt: skip
        templates.append(np.concatenate(parts))
    noise = []
    for b in range(draws):
        parts = []
        for k, r in enumerate(records):
            n = SensorNoise(2 * noise_psd, seed=seed + len(records) * b + k).sample(r.accelerations.shape, r.fs)
            parts.append(probe._keep(r, contact_accelerations(r.model, n, r.fs, f_low)))
        noise.append(np.concatenate(parts))
    return Locator(changes.centres, float(length), span, f_low, stride, np.array(templates), np.array(noise))


def locate_profile(model, pairs, length: float, f1: float, noise_psd: float) -> ProfileLocation:
    """The zone of ``length`` [m] whose loss best explains the apparent profile's change (module
    docstring).

    Parameters
    ----------
    model : BridgeModel
        The sound bridge (a ``beam_bridge``).
    pairs : list of (Record, Record)
        (sound, damaged) surveys at the same speeds along the same path, one pair per speed.
    length : float
        [m] of the zone.
    f1 : float
        [Hz] the bridge's first frequency (the low-pass is ``LOWPASS_SHARE`` of it).
    noise_psd : float
        The accelerometers' noise, one-sided PSD [(m/s^2)^2/Hz] (``SensorNoise``), for the bootstrap.
    """
    if not pairs:
        raise ValueError("locate_profile: pairs must hold at least one (sound, damaged) pair of records")
    locator = make_locator(model, [s for s, _ in pairs], length, f1, noise_psd)
    return locator.locate(locator.difference(pairs))
