sweep --from F --to acc --freq 1:1000:1e12
