# Error models (vision/point_uncertainty.h) fitted by scripts/calibrate.py from:
#   results/cal (scripts/campaign.py run scenes/campaigns/calibration.yaml --dir results/cal)
fast: {model_floor_px: 0.3399, model_size_gain: 0.1349, model_noise_gain: 7.433e-08}
fast+fit: {model_floor_px: 8.969e-29, model_size_gain: 0.3076, model_noise_gain: 1.091e-06, model_fit_scale: 1.563, model_fit_floor_px: 0.00378}
fast+subpix: {model_floor_px: 0.1222, model_size_gain: 0.1195, model_noise_gain: 0.2016}
fast9-cv: {model_floor_px: 0.09246, model_size_gain: 0.3311, model_noise_gain: 4.675e-08}
fast9-cv+fit: {model_floor_px: 3.262e-08, model_size_gain: 0.2698, model_noise_gain: 1.711e-28, model_fit_scale: 1.554, model_fit_floor_px: 0.00393}
fast9-cv+subpix: {model_floor_px: 0.1121, model_size_gain: 0.2493, model_noise_gain: 2.488e-08}
harris: {model_floor_px: 0.233, model_size_gain: 0.1248, model_noise_gain: 7.943e-08}
harris+fit: {model_floor_px: 1.854, model_size_gain: 2.018e-16, model_noise_gain: 2.178e-07, model_fit_scale: 1.595, model_fit_floor_px: 0.003856}
harris+subpix: {model_floor_px: 0.1679, model_size_gain: 0.1004, model_noise_gain: 1.009e-07}
harris-cv: {model_floor_px: 0.3549, model_size_gain: 0.0983, model_noise_gain: 0.2002}
harris-cv+fit: {model_floor_px: 1.625, model_size_gain: 2.66e-14, model_noise_gain: 1.277e-06, model_fit_scale: 1.595, model_fit_floor_px: 0.003811}
harris-cv+subpix: {model_floor_px: 0.2051, model_size_gain: 0.1086, model_noise_gain: 0.2029}
shi-tomasi-cv: {model_floor_px: 0.2496, model_size_gain: 0.09076, model_noise_gain: 2.292e-07}
shi-tomasi-cv+fit: {model_floor_px: 0.9421, model_size_gain: 4.216e-155, model_noise_gain: 4.691e-07, model_fit_scale: 1.548, model_fit_floor_px: 0.003848}
shi-tomasi-cv+subpix: {model_floor_px: 0.1666, model_size_gain: 0.08862, model_noise_gain: 3.236e-07}
susan: {model_floor_px: 0.9265, model_size_gain: 0.2182, model_noise_gain: 2.418e-07}
susan+fit: {model_floor_px: 2.766, model_size_gain: 3.067e-08, model_noise_gain: 2.497e-35, model_fit_scale: 1.587, model_fit_floor_px: 0.003782}
susan+subpix: {model_floor_px: 1.3e-77, model_size_gain: 0.1915, model_noise_gain: 6.33e-08}
