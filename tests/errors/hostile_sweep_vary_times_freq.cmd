sweep --from F --to acc --freq 1:100:1000000 --vary c=1:1:100 --force -o /dev/null
