modes --vary Omega=0Hz:1Hz:infinity
