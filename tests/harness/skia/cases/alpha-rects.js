// Translucent rects at fractional positions, accumulating (no clear after frame 0).
// frames: 0,1,30,60
// expect: 0 5 5 255 0 0 128
// expect: 0 25 5 0 0 0 0
if(frame==1){c.width=1920;x.fillStyle=R(255,0,0,.5);x.fillRect(0,0,20,20)}
for(i=0;i<20;i++){x.fillStyle=R(i*12,255-i*12,128,.05);x.fillRect(100+i*80+S(t+i)*40,200+C(t*2+i)*100,300.5,300.25)}
