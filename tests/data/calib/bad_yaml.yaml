name: broken
vehicle: {wheelbase: 2.8
cameras: [
