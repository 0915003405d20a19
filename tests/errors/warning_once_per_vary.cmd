modes --vary k=1e5:1e5:3e5
