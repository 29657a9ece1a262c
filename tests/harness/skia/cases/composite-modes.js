// Composite modes on a grid of overlapping squares and discs. On odd frames (n even) one of the
// modes that also clear everything outside the source (source-in, copy, destination-in,
// source-out, destination-atop) then draws a disc: it leaves only what lies under that disc.
// frames: 0,1,2,3,4,5,6,7,8,9,30
// expect: 0 50 50 0 0 0 0
// expect: 1 50 50 255 100 0 204
c.width=1920
modes=['source-over','source-atop','destination-over','destination-out','xor','lighter','multiply','screen','overlay','darken','lighten','color-dodge','color-burn','hard-light','soft-light','difference','exclusion','hue','saturation','color','luminosity']
for(i=0;i<modes.length;i++){X=(i%7)*260+20;Y=50+(i/7|0)*320
x.globalCompositeOperation='source-over';x.fillStyle=R(255,100,0,.8);x.fillRect(X,Y,150,150)
x.globalCompositeOperation=modes[i];x.fillStyle=R(0,100,255,.7);x.beginPath();x.arc(X+150,Y+150,80+S(t)*10,0,7);x.fill()}
if(frame%2){x.globalCompositeOperation=['source-in','copy','destination-in','source-out','destination-atop'][(frame>>1)%5]
x.beginPath();x.arc(1700+S(t)*100,800,150,0,7);x.fill()}
