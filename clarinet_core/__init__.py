"""clarinet_core: the physics behind the executable edition of
*Analytical determination of the attack transient in a clarinet with
time-varying blowing pressure* (Almeida, Bergeot, Vergez, Gazengel).

The names below are the core: the lossless (and lossy, ``lam``) Raman map,
fixed points and thresholds, simulations, the invariant curve, the envelope
theory and the prediction recipe. They need numpy, scipy, mpmath and gmpy2
(platformdirs for the cache directory, :mod:`clarinet_core.experiments.paths`); figures,
explorers and the book need the ``[book]`` extra.
"""
from clarinet_core._version import __version__
from clarinet_core.model.raman import (F, G, G_inverse, dG, incoming_wave,
                                       pressure_from_x)
from clarinet_core.theory.fixed_point import (GAMMA_ST, beta, lam_min, check_loss,
                                              gamma_st, sqrt_gamma_st,
                                              gamma_st_small_loss, gamma_ss,
                                              gamma_extinction, gamma_beating,
                                              fixed_point, fixed_point_s, fixed_point_p,
                                              dG_fixed, d2G_fixed, ln_abs_dG_fixed,
                                              static_growth_iterations,
                                              static_transient_envelope,
                                              two_state_amplitude, two_state_x,
                                              static_bifurcation)
from clarinet_core.model.profiles import (ramp_profile, linear_ramp,
                                          exponential_profile, raised_cosine_profile,
                                          user_profile, equivalent_ramp,
                                          interruption_index, uniform_noise,
                                          steps_to_reach, last_step_below)
from clarinet_core.numerics.conventions import W_MACRO, FLOAT64_PRECISION
from clarinet_core.model.simulation import (simulate, simulate_profile,
                                            simulate_ensemble,
                                            simulate_ensemble_profile, iterate_constant)
from clarinet_core.theory.invariant import (perturbation_terms, perturbation_taylor,
                                            invariant_curve, invariant_curve_grid,
                                            series_error_estimate, optimal_truncation,
                                            series_residual)
from clarinet_core.theory.envelope import (I_tilde, I_tilde_quadratic,
                                           I_tilde_second_derivative, I_integral,
                                           log_w_tilde, w_tilde, log_w_min, w_min,
                                           n_perturbation_terms, log_A, log_B_integral,
                                           log_B_simplified, log_B_erf, log_K_constant)
from clarinet_core.theory.noise import dG_dgamma, log_B_gamma_noise
from clarinet_core.theory.threshold import dynamic_threshold
from clarinet_core.theory.onset import (Onset, OnsetNotReached, envelope_level,
                                        pressure_jump, crossing_gamma)
from clarinet_core.theory.recipe import (Prediction, predict_envelope, reference_curve,
                                         actual_envelope, ramp_actual_envelope,
                                         observed_onset, observed_threshold,
                                         simulated_onset, threshold_iteration)

__all__ = [
    # model: the map of the reed and resonator
    "F", "G", "G_inverse", "dG", "incoming_wave", "pressure_from_x",
    # fixed points and static thresholds
    "GAMMA_ST", "beta", "lam_min", "check_loss", "gamma_st", "sqrt_gamma_st",
    "gamma_st_small_loss", "gamma_ss", "gamma_extinction", "gamma_beating",
    "fixed_point", "fixed_point_s", "fixed_point_p", "dG_fixed", "d2G_fixed",
    "ln_abs_dG_fixed", "static_growth_iterations", "static_transient_envelope",
    "two_state_amplitude", "two_state_x", "static_bifurcation",
    # profiles of the mouth pressure
    "ramp_profile", "linear_ramp", "exponential_profile", "raised_cosine_profile",
    "user_profile", "equivalent_ramp", "interruption_index", "uniform_noise",
    "steps_to_reach", "last_step_below",
    # conventions
    "W_MACRO", "FLOAT64_PRECISION",
    # simulation
    "simulate", "simulate_profile", "simulate_ensemble", "simulate_ensemble_profile",
    "iterate_constant",
    # invariant curve
    "perturbation_terms", "perturbation_taylor", "invariant_curve",
    "invariant_curve_grid", "series_error_estimate", "optimal_truncation",
    "series_residual",
    # envelope theory
    "I_tilde", "I_tilde_quadratic", "I_tilde_second_derivative", "I_integral",
    "log_w_tilde", "w_tilde", "log_w_min", "w_min", "n_perturbation_terms", "log_A",
    "log_B_integral", "log_B_simplified", "log_B_erf", "log_K_constant",
    # noise on γ and the dynamic threshold
    "dG_dgamma", "log_B_gamma_noise", "dynamic_threshold",
    # onset criteria
    "Onset", "OnsetNotReached", "envelope_level", "pressure_jump", "crossing_gamma",
    # prediction recipe
    "Prediction", "predict_envelope", "reference_curve", "actual_envelope",
    "ramp_actual_envelope", "observed_onset", "observed_threshold", "simulated_onset",
    "threshold_iteration",
]
