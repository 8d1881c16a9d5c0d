depth_mode: NFOV_2X2BINNED
artery_side: right
patient_body_id: 1
