sweep --from d --to F --freq 0:100:10:lin
