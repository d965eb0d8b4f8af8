# expect: vehicle
vehicle: [1, 2]
