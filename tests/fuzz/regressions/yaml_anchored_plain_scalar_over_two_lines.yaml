&ngun4NA4NAEx  7]! 
F oN