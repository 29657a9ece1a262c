// Additive blending ('lighter') of overlapping translucent discs; cleared each frame.
// frames: 0,30,60
// expect: 0 10 10 255 0 0 255
// expect: 0 30 10 255 0 0 128
c.width=1920
x.globalCompositeOperation='lighter'
x.fillStyle=R(255,0,0,.5);x.fillRect(0,0,20,20);x.fillRect(0,0,40,20)
for(i=0;i<30;i++){x.fillStyle=R(40+i*7,90,255-i*8,.4);x.beginPath();x.arc(960+S(t+i)*500,540+C(t*1.3+i*2)*300,120,0,7);x.fill()}
