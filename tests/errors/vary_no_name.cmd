sweep --from F --to acc --freq 1:10:3 --vary =1Hz:1Hz:2Hz
