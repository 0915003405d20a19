modes --vary Omega=0Hz:0.001Hz:100Hz
