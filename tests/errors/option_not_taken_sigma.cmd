campbell --vary Omega=0:1:2 --sigma
