modes --vary Omega=0:0.01:30
