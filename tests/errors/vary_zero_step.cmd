modes --vary Omega=1Hz:0Hz:2Hz
