# FLIR A300 radiometric LWIR camera, 25 deg lens. Sources: FLIR A300 datasheet (resolution,
# field of view, frame rate, NETD, accuracy, band, f-number, focal length, detector pitch,
# dynamic range); values marked "estimate" are not published.
type: thermal
description: FLIR A300 uncooled microbolometer, 7.5-13 um, 25 x 18.8 deg lens

# Camera
width_px: 320
height_px: 240
hfov_deg: 25.0                # datasheet (f = 18 mm; fx = 160 / tan(12.5 deg) = 721.7 px)
vfov_deg: 18.8
distortion: [0, 0, 0, 0, 0]   # ideal lens; put calibrated k1 k2 p1 p2 k3 here or in a scenario
rate_hz: 30                   # datasheet: 30 Hz version (a 9 Hz version exists)
time_offset_s: 0
max_range_m: 500              # LWIR sees the whole drift

# Thermal response
band_um: [7.5, 13.0]          # datasheet spectral range
netd_k: 0.05                  # datasheet: < 50 mK at 30 C
accuracy_k: 2.0               # datasheet: +-2 C or +-2 % of reading
focal_length_mm: 18           # datasheet
f_number: 1.3                 # datasheet
pixel_pitch_um: 25            # datasheet
psf_sigma_px: 0.7             # diffraction 0.42 lambda N / pitch = 0.22 px at 10 um, plus
                              # defocus (estimate)
vignetting: 0.1               # estimate
fpn_sigma_k: 0.02             # residual after non-uniformity correction (estimate)
time_constant_s: 0.012        # typical microbolometer thermal time constant (estimate)
adc_bits: 14                  # datasheet: 14-bit dynamic range
output_mode: radiometric      # apparent temperature; `relative` mimics the Stanford camera
