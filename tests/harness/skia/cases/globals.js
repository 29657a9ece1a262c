// Dwitter-isms: implicit globals kept across frames, state on u, the frame counter, seeded Math.random.
// frames: 0,1,2,60
// expect: 2 0 0 0 0 0 255
u.k=(u.k||0)+1;n=(typeof n=='undefined'?0:n)+1
x.fillStyle='#000';if(frame==3&&u.k==3&&n==3&&(t*60|0)==2&&t>2/60)x.fillRect(0,0,1,1)
x.fillStyle=R(Math.random()*255,99,99);x.fillRect(10+frame*5,10,4,4)
