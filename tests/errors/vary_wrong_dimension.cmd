modes --vary Omega=1m:1Hz:2Hz
