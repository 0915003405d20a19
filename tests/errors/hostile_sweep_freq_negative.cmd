sweep --from d --to F --freq -5:100:10:lin
