modes --vary Omega=0Hz:1e-300Hz:100Hz
