compare /dev/zero
