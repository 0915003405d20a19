sweep --from d --to F --freq 1:100:200000
