// drawImage of the canvas through a filter and with a shadow; a shadow and a filter at once.
// frames: 0
c.width=400;c.height=300
x.fillStyle='#e40';x.fillRect(20,20,150,100)
x.filter='blur(4px) saturate(2)';x.drawImage(c,200,0)
x.filter='none';x.shadowColor='#000';x.shadowBlur=15;x.drawImage(c,0,150,200,150)
x.shadowColor='#0af';x.shadowBlur=30;x.filter='blur(3px)';x.fillStyle='#fff';x.fillRect(260,180,100,60)
