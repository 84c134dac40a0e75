# operator_station executable
