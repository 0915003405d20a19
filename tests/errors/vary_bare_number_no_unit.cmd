modes --vary Omega1=10:10:30
