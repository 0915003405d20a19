modes --band 50:300
