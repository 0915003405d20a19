info --band 50:300
