modes --vary Omega=1Hz:2Hz
