"""Frequency-domain analyses of the linear(ised) model: the linear model (:mod:`.linear`), modes,
Campbell data, the Fourier series of the excitation, the exact periodic steady state and absorber
tuning.
"""
