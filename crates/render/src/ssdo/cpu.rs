// CPU port: to be written
