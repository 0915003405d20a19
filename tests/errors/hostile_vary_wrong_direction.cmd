modes --vary Omega=0Hz:-1Hz:100Hz
